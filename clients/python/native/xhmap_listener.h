/* libxhmap_listener: receives the xhmap topics over Fast DDS and copies each
 * sample into flat C structs, for ctypes (the xhmap_listener Python package)
 * or any C caller. No ROS is needed.
 *
 * Topics, by listener kind (DDS names; a ROS namespace goes after "rt/"):
 *   XHMAP_LISTENER_GRID         rt/obstacles/grid    nav_msgs::msg::dds_::OccupancyGrid_
 *                               QoS profile "map" (reliable, transient local: a new
 *                               listener gets the last grid)
 *   XHMAP_LISTENER_TRACKS       rt/obstacles/tracks  xhmap_msgs::msg::dds_::ObstacleArray_
 *                               QoS profile "default"
 *   XHMAP_LISTENER_DIAGNOSTICS  rt/diagnostics       diagnostic_msgs::msg::dds_::DiagnosticArray_
 *                               QoS profile "default"
 *   XHMAP_LISTENER_IMU          rt/tilt/imu          sensor_msgs::msg::dds_::Imu_
 *                               QoS profile "sensor_data"
 * QoS and transport come from the project's Fast DDS XML profiles file
 * (qos_profiles/xhmap_profiles.xml), exactly as the services use them.
 *
 * Ownership: a successful take points '*sample' at a struct owned by the
 * listener. That struct and every pointer in it (strings, cells, arrays)
 * stay valid until the next take on the same listener, whatever its result,
 * or until the listener is destroyed. Copy what you keep.
 *
 * Threads: every function may be called from any thread. Takes on one
 * listener are serialised (a take holds its listener for up to its
 * timeout); takes on different listeners run concurrently. Destroy a
 * listener only when no other call on it is running. Listeners created with
 * the same domain, transport profile and profiles file share one DDS
 * participant, which lives as long as the last of them.
 *
 * Units: times are builtin_interfaces/Time (sec, nanosec); lengths [m],
 * angles [rad], as in the ROS messages. Quaternions are (x, y, z, w).
 * Covariances are row-major 3x3.
 */
#ifndef XHMAP_CLIENTS_PYTHON_NATIVE_XHMAP_LISTENER_H_
#define XHMAP_CLIENTS_PYTHON_NATIVE_XHMAP_LISTENER_H_

#include <stddef.h>
#include <stdint.h>

#if defined(__GNUC__)
#define XHMAP_LISTENER_API __attribute__((visibility("default")))
#else
#define XHMAP_LISTENER_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Changes whenever a struct or a signature below changes. */
#define XHMAP_LISTENER_API_VERSION 2

/* Listener kinds (the topic to subscribe to). */
#define XHMAP_LISTENER_GRID 0
#define XHMAP_LISTENER_TRACKS 1
#define XHMAP_LISTENER_DIAGNOSTICS 2
#define XHMAP_LISTENER_IMU 3

/* Results of the take functions. */
#define XHMAP_LISTENER_OK 0               /* '*sample' points at a new sample */
#define XHMAP_LISTENER_TIMEOUT 1          /* no sample within the timeout */
#define XHMAP_LISTENER_WRONG_KIND 2       /* e.g. take_grid on a tracks listener */
#define XHMAP_LISTENER_INVALID_ARGUMENT 3 /* a NULL listener or sample pointer */
#define XHMAP_LISTENER_ERROR 4            /* unexpected failure (out of memory) */

typedef struct xhmap_listener xhmap_listener;

typedef struct {
  int32_t sec;
  uint32_t nanosec;
} xhmap_listener_time;

typedef struct {
  xhmap_listener_time stamp;
  const char* frame_id;
} xhmap_listener_header;

/* nav_msgs/OccupancyGrid. Cells are row-major starting at the origin cell:
 * -1 unknown, 0 free, 1..100 occupied probability. */
typedef struct {
  xhmap_listener_header header;
  xhmap_listener_time map_load_time;
  float resolution_m;           /* [m/cell] */
  uint32_t width;               /* [cells] */
  uint32_t height;              /* [cells] */
  double origin_position_m[3];  /* corner of cell (0, 0) in frame_id */
  double origin_orientation[4]; /* quaternion x, y, z, w */
  const int8_t* data;           /* data_size cells as sent (Nav2: width * height) */
  uint32_t data_size;
} xhmap_listener_grid;

/* xhmap_msgs/Obstacle: one tracked obstacle in base_link (REP-103). */
typedef struct {
  uint32_t id;
  uint32_t detection_count;
  double position_m[3];
  double position_covariance[9]; /* [m^2] */
  double velocity_mps[3];
  double velocity_covariance[9]; /* [m^2/s^2] */
  double size_m[3];              /* extent along x, y, z */
  double age_s;                  /* since the first detection */
} xhmap_listener_obstacle;

/* xhmap_msgs/ObstacleArray. */
typedef struct {
  xhmap_listener_header header;
  const xhmap_listener_obstacle* obstacles;
  uint32_t obstacle_count;
} xhmap_listener_tracks;

/* diagnostic_msgs/KeyValue. */
typedef struct {
  const char* key;
  const char* value;
} xhmap_listener_key_value;

/* diagnostic_msgs/DiagnosticStatus. level: 0 OK, 1 WARN, 2 ERROR, 3 STALE. */
typedef struct {
  uint8_t level;
  const char* name;
  const char* message;
  const char* hardware_id;
  const xhmap_listener_key_value* values;
  uint32_t value_count;
} xhmap_listener_diagnostic_status;

/* diagnostic_msgs/DiagnosticArray. */
typedef struct {
  xhmap_listener_header header;
  const xhmap_listener_diagnostic_status* status;
  uint32_t status_count;
} xhmap_listener_diagnostics;

/* sensor_msgs/Imu. A covariance whose element 0 is -1 means "not measured". */
typedef struct {
  xhmap_listener_header header;
  double orientation[4]; /* quaternion x, y, z, w */
  double orientation_covariance[9];
  double angular_velocity_radps[3];
  double angular_velocity_covariance[9];
  double linear_acceleration_mps2[3];
  double linear_acceleration_covariance[9];
} xhmap_listener_imu;

/* XHMAP_LISTENER_API_VERSION of the library. */
XHMAP_LISTENER_API int32_t xhmap_listener_api_version(void);

/* sizeof the struct named without its prefix ("time", "header", "grid",
 * "obstacle", "tracks", "key_value", "diagnostic_status", "diagnostics",
 * "imu"), or 0 for another name: lets a binding check its layout. */
XHMAP_LISTENER_API size_t xhmap_listener_struct_size(const char* name);

/* Creates a listener of 'kind' (XHMAP_LISTENER_GRID ...).
 *   domain_id          0..232, or -1 for ROS_DOMAIN_ID (0 when unset)
 *   ros_namespace      inserted after "rt/" in the topic name; NULL or "" for none
 *   transport_profile  participant profile of the XML file ("default",
 *                      "localhost", "udp", "discovery_client"); NULL or "" for
 *                      "default". ROS_LOCALHOST_ONLY=1 and
 *                      ROS_AUTOMATIC_DISCOVERY_RANGE other than SUBNET
 *                      replace it, ROS_STATIC_PEERS adds to it (see the
 *                      README's ROS 2 variables).
 *   profiles_file      Fast DDS XML profiles file; NULL or "" for the one
 *                      FASTRTPS_DEFAULT_PROFILES_FILE names
 * Returns NULL on failure and writes why into 'error' (NUL-terminated, cut
 * to error_size; 'error' may be NULL). */
XHMAP_LISTENER_API xhmap_listener* xhmap_listener_create(int32_t kind, int32_t domain_id,
                                                         const char* ros_namespace,
                                                         const char* transport_profile,
                                                         const char* profiles_file, char* error,
                                                         size_t error_size);

/* As xhmap_listener_create, with the largest serialized sample the listener
 * takes [bytes]; larger ones, and bytes that are not a valid sample, are
 * dropped and counted (xhmap_listener_dropped). 0 takes the kind's default:
 * grid 64 MiB (an 8192 x 8192 grid), tracks and diagnostics 1 MiB, imu
 * 64 KiB. Sequences are bounded by the bytes that carry them, so a listener
 * never holds much more than this for one sample. */
XHMAP_LISTENER_API xhmap_listener* xhmap_listener_create_limited(
    int32_t kind, int32_t domain_id, const char* ros_namespace, const char* transport_profile,
    const char* profiles_file, uint32_t max_sample_bytes, char* error, size_t error_size);

/* Samples dropped since the listener was created: bytes that did not
 * deserialize ('*malformed') and samples above the size limit
 * ('*oversized'). Either pointer may be NULL. Returns XHMAP_LISTENER_OK, or
 * XHMAP_LISTENER_INVALID_ARGUMENT for a NULL listener. */
XHMAP_LISTENER_API int32_t xhmap_listener_dropped(const xhmap_listener* listener,
                                                  uint64_t* malformed, uint64_t* oversized);

/* Deletes the reader (and the participant when no other listener uses it).
 * NULL is ignored. */
XHMAP_LISTENER_API void xhmap_listener_destroy(xhmap_listener* listener);

/* The DDS topic name, e.g. "rt/obstacles/grid"; valid while the listener lives. */
XHMAP_LISTENER_API const char* xhmap_listener_topic_name(const xhmap_listener* listener);

/* Writers currently matched on the topic, or -1 for a NULL listener. */
XHMAP_LISTENER_API int32_t xhmap_listener_matched_writers(const xhmap_listener* listener);

/* Take the oldest unread sample, waiting up to timeout_ms for one (0 polls,
 * a negative value waits without limit). Return XHMAP_LISTENER_OK with
 * '*sample' set, or another result with '*sample' set to NULL. */
XHMAP_LISTENER_API int32_t xhmap_listener_take_grid(xhmap_listener* listener, int32_t timeout_ms,
                                                    const xhmap_listener_grid** sample);
XHMAP_LISTENER_API int32_t xhmap_listener_take_tracks(xhmap_listener* listener, int32_t timeout_ms,
                                                      const xhmap_listener_tracks** sample);
XHMAP_LISTENER_API int32_t xhmap_listener_take_diagnostics(
    xhmap_listener* listener, int32_t timeout_ms, const xhmap_listener_diagnostics** sample);
XHMAP_LISTENER_API int32_t xhmap_listener_take_imu(xhmap_listener* listener, int32_t timeout_ms,
                                                   const xhmap_listener_imu** sample);

#ifdef __cplusplus
}
#endif

#endif /* XHMAP_CLIENTS_PYTHON_NATIVE_XHMAP_LISTENER_H_ */
