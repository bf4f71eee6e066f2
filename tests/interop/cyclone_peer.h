/* The parts of the Cyclone DDS interop peer (cyclone_peer.c describes the
 * program): its options, the DDS entities of one peer, the field checks that
 * print MISMATCH lines, and the grid and disparity modes. */
#ifndef XHMAP_INTEROP_CYCLONE_PEER_H_
#define XHMAP_INTEROP_CYCLONE_PEER_H_

#include <stdbool.h>
#include <stdint.h>

#include "dds/dds.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "stereo_msgs/msg/DisparityImage.h"
#include "tf2_msgs/msg/TFMessage.h"

/* Exit status of the program. */
enum {
  kExitOk = 0,
  kExitMismatch = 1,
  kExitUsage = 2,
  kExitTimeout = 3,
  kExitDdsError = 4,
};

/* The program name that prefixes messages on stderr. */
extern const char kProgram[];
/* How long a sender waits after its last write, so the data can drain. */
extern const dds_duration_t kLinger;

typedef enum {
  kModeSendGrid,
  kModeRecvGrid,
  kModeSendDisparity,
  kModeRecvDisparity,
  kModeRecvTf,
  kModeRecvGraph,
} PeerMode;

typedef struct {
  PeerMode mode;
  int32_t domain;          /* -1 until given */
  const char* topic;       /* full DDS topic name, e.g. "rt/obstacles/grid"; recv-graph:
                              one the node must write or read */
  double timeout_s;        /* [s] overall budget for matching and receiving */
  int32_t count;           /* samples to write or check; 0 = the mode's default */
  const char* config_path; /* NULL: CYCLONEDDS_URI or Cyclone's defaults */
  const char* corrupt;     /* NULL, or the field a sender writes wrong */
  bool live;               /* recv-grid: a live service's grid, not the pattern */
  double rate_hz;          /* send-disparity: images a second */
  const char* node;        /* recv-graph: the node, "/namespace/name" */
  const char* enclave;     /* recv-graph: the enclave its participant must announce */
} PeerOptions;

typedef struct {
  dds_entity_t participant;
  dds_entity_t endpoint; /* the writer or the reader */
  dds_entity_t waitset;  /* wakes on publication matched (writer) or data (reader) */
} Peer;

static inline bool IsGridMode(PeerMode mode) {
  return mode == kModeSendGrid || mode == kModeRecvGrid;
}

/* The modes on the "map" QoS (reliable, transient local, keep last 1): the
 * grid, and tf_static as ROS 2's static broadcaster writes it. */
static inline bool UsesMapQos(PeerMode mode) { return IsGridMode(mode) || mode == kModeRecvTf; }

static inline bool IsSendMode(PeerMode mode) {
  return mode == kModeSendGrid || mode == kModeSendDisparity;
}

/* cyclone_peer_args.c */

/* Fills 'options' from the command line; prints the problem and the usage to
 * stderr and returns false when the arguments are not usable. */
bool ParseArgs(int argc, char** argv, PeerOptions* options);

/* cyclone_peer.c */

/* Reports a failed dds_* call; entity handles are negative return codes on
 * failure, so they go through here too. */
bool DdsOk(dds_return_t rc, const char* what);

/* 'timeout_s' from now. */
dds_time_t Deadline(double timeout_s);

/* Blocks until at least one reader matches the writer or the deadline passes;
 * prints MATCHED or TIMEOUT. */
int WaitForReader(const PeerOptions* options, const Peer* peer, dds_time_t deadline);

/* Each prints "MISMATCH <type> <field>: expected ..., got ..." and returns
 * false when the values differ. Floats and doubles compare exactly: both
 * peers start from the same literal. */
bool ExpectInt(const char* type, const char* field, long long expected, long long got);
bool ExpectFloat(const char* type, const char* field, float expected, float got);
bool ExpectDouble(const char* type, const char* field, double expected, double got);
bool ExpectString(const char* type, const char* field, const char* expected, const char* got);
/* The stamp and frame_id of a header, field names prefixed by 'prefix'. */
bool ExpectHeader(const char* type, const char* prefix,
                  const struct std_msgs_msg_dds__Header_* header, int32_t sec, uint32_t nanosec,
                  const char* frame_id);

/* cyclone_peer_grid.c */

/* Every field against interop_pattern.h; prints the first mismatch. */
bool CheckGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid);
/* The rules Nav2 applies to a grid it is given, plus "shows something":
 * at least one free and one occupied cell. Prints the verdict. */
bool CheckLiveGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic);
void PrintGridOk(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic, int32_t count);
/* Writes first, then waits for a reader: a reader that joins later must get
 * the grid from the writer's transient-local history. */
int SendGrid(const PeerOptions* options, const Peer* peer);

/* cyclone_peer_disparity.c */

/* Every field and pixel against interop_pattern.h; prints the first mismatch. */
bool CheckDisparity(const stereo_msgs_msg_dds__DisparityImage_* disparity);
void PrintDisparityOk(const stereo_msgs_msg_dds__DisparityImage_* disparity, const char* topic,
                      int32_t count);
/* Waits for a reader, then writes options->count images at options->rate_hz,
 * on a fixed schedule (a late write does not push the later ones back). */
int SendDisparity(const PeerOptions* options, const Peer* peer);

/* cyclone_peer_graph.c */

/* Reads ros_discovery_info until options->node is announced with exactly
 * the endpoints Cyclone discovers for its participant, one on
 * options->topic, and options->enclave in the participant's USER_DATA;
 * prints OK (0), or at the deadline MISMATCH (1, the node was announced)
 * or TIMEOUT (3). */
int ReceiveGraph(const PeerOptions* options, const Peer* peer);

#endif /* XHMAP_INTEROP_CYCLONE_PEER_H_ */
