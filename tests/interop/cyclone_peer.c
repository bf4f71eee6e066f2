/* Cyclone DDS peer for the interop tests.
 *
 *   xhmap_cyclone_peer MODE --domain N --topic T [--timeout S] [--count K] [--config FILE]
 *                      [--corrupt FIELD]
 *
 * MODE is one of
 *   send-grid       writes K OccupancyGrid samples (default 1) with the "map" QoS
 *                   (reliable, transient local, keep last 1), then waits for a
 *                   reader to match and acknowledge them;
 *   recv-grid       reads K grids (default 1) with the "map" QoS, so a grid
 *                   written before it started is delivered too;
 *   send-disparity  waits for a reader, then writes K DisparityImage samples
 *                   (default 20) 50 ms apart with the "sensor_data" QoS
 *                   (best effort, volatile, keep last 5);
 *   recv-disparity  reads K disparity images (default 1) with "sensor_data".
 * Every sample is built from, or checked field by field against,
 * interop_pattern.h. Senders linger 1 s after their last write so the data
 * can drain before the participant is deleted. --corrupt FIELD makes a sender
 * change one field away from the pattern, to prove that a receiver (of any
 * vendor) notices: header.frame_id, info.resolution or data for grids,
 * image.encoding, image.data or delta_d for disparity images.
 *
 * stdout carries one line per event (READY, MATCHED, WROTE, OK, MISMATCH,
 * TIMEOUT); errors go to stderr. Exit status: 0 success, 1 a field differs
 * from the pattern, 2 bad arguments, 3 timeout (no sample or no matching
 * reader), 4 a DDS call failed.
 *
 * Networking comes from the Cyclone configuration: CYCLONEDDS_URI, or
 * --config FILE, which takes precedence.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dds/dds.h"
#include "nav_msgs/msg/OccupancyGrid.h"
#include "stereo_msgs/msg/DisparityImage.h"
#include "tests/interop/interop_pattern.h"

enum {
  kExitOk = 0,
  kExitMismatch = 1,
  kExitUsage = 2,
  kExitTimeout = 3,
  kExitDdsError = 4,
};

static const char kProgram[] = "xhmap_cyclone_peer";
static const double kDefaultTimeoutS = 10.0;
static const int32_t kDefaultDisparityWrites = 20;
static const dds_duration_t kDisparityPeriod = DDS_MSECS(50);
static const dds_duration_t kLinger = DDS_SECS(1);
static const dds_duration_t kReliableMaxBlocking = DDS_MSECS(100);

typedef enum {
  kModeSendGrid,
  kModeRecvGrid,
  kModeSendDisparity,
  kModeRecvDisparity,
} PeerMode;

typedef struct {
  PeerMode mode;
  int32_t domain;          /* -1 until given */
  const char* topic;       /* full DDS topic name, e.g. "rt/obstacles/grid" */
  double timeout_s;        /* [s] overall budget for matching and receiving */
  int32_t count;           /* samples to write or check; 0 = the mode's default */
  const char* config_path; /* NULL: CYCLONEDDS_URI or Cyclone's defaults */
  const char* corrupt;     /* NULL, or the field a sender writes wrong */
  bool live;               /* recv-grid: a live service's grid, not the pattern */
} PeerOptions;

typedef struct {
  dds_entity_t participant;
  dds_entity_t endpoint; /* the writer or the reader */
  dds_entity_t waitset;  /* wakes on publication matched (writer) or data (reader) */
} Peer;

static bool IsGridMode(PeerMode mode) { return mode == kModeSendGrid || mode == kModeRecvGrid; }

static bool IsSendMode(PeerMode mode) {
  return mode == kModeSendGrid || mode == kModeSendDisparity;
}

static const char* TypeLabel(PeerMode mode) {
  return IsGridMode(mode) ? "OccupancyGrid" : "DisparityImage";
}

/* ---------------------------------------------------------------- arguments */

static void PrintUsage(FILE* out) {
  fprintf(out,
          "usage: %s MODE --domain N --topic T [--timeout S] [--count K] [--config FILE]\n"
          "  MODE      send-grid | recv-grid | send-disparity | recv-disparity\n"
          "  --domain  DDS domain id, 0..232\n"
          "  --topic   full DDS topic name, e.g. rt/obstacles/grid\n"
          "  --timeout seconds to wait for a match or a sample (default %.0f)\n"
          "  --count   samples to write or to check (default: send-disparity %d, others 1)\n"
          "  --config  Cyclone DDS XML configuration file (default: CYCLONEDDS_URI)\n"
          "  --live 1  recv-grid: accept any well-formed grid (a running service's): frame_id\n"
          "            set, data = width * height cells in -1..100, unit origin quaternion\n"
          "  --corrupt send one field wrong: header.frame_id | info.resolution | data (grid),\n"
          "            image.encoding | image.data | delta_d (disparity)\n",
          kProgram, kDefaultTimeoutS, (int)kDefaultDisparityWrites);
}

static bool UsageError(const char* message, const char* value) {
  if (value != NULL) {
    fprintf(stderr, "%s: %s: '%s'\n", kProgram, message, value);
  } else {
    fprintf(stderr, "%s: %s\n", kProgram, message);
  }
  PrintUsage(stderr);
  return false;
}

static bool ParseInt(const char* text, long min, long max, int32_t* out) {
  char* end = NULL;
  errno = 0;
  const long value = strtol(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value < min || value > max) {
    return false;
  }
  *out = (int32_t)value;
  return true;
}

static bool ParseSeconds(const char* text, double* out) {
  char* end = NULL;
  errno = 0;
  const double value = strtod(text, &end);
  /* Written so that NaN fails too. */
  if (errno != 0 || end == text || *end != '\0' || !(value > 0.0 && value <= 86400.0)) {
    return false;
  }
  *out = value;
  return true;
}

static bool ParseArgs(int argc, char** argv, PeerOptions* options) {
  options->domain = -1;
  options->topic = NULL;
  options->timeout_s = kDefaultTimeoutS;
  options->count = 0;
  options->config_path = NULL;
  options->corrupt = NULL;
  options->live = false;
  if (argc < 2) {
    return UsageError("missing MODE", NULL);
  }
  const char* mode = argv[1];
  if (strcmp(mode, "send-grid") == 0) {
    options->mode = kModeSendGrid;
  } else if (strcmp(mode, "recv-grid") == 0) {
    options->mode = kModeRecvGrid;
  } else if (strcmp(mode, "send-disparity") == 0) {
    options->mode = kModeSendDisparity;
  } else if (strcmp(mode, "recv-disparity") == 0) {
    options->mode = kModeRecvDisparity;
  } else {
    return UsageError("unknown MODE", mode);
  }
  for (int i = 2; i < argc; i += 2) {
    const char* flag = argv[i];
    if (i + 1 >= argc) {
      return UsageError("missing value after", flag);
    }
    const char* value = argv[i + 1];
    if (strcmp(flag, "--domain") == 0) {
      if (!ParseInt(value, 0, 232, &options->domain)) {
        return UsageError("--domain must be an integer in 0..232", value);
      }
    } else if (strcmp(flag, "--topic") == 0) {
      if (value[0] == '\0') {
        return UsageError("--topic must not be empty", value);
      }
      options->topic = value;
    } else if (strcmp(flag, "--timeout") == 0) {
      if (!ParseSeconds(value, &options->timeout_s)) {
        return UsageError("--timeout must be a number of seconds in (0, 86400]", value);
      }
    } else if (strcmp(flag, "--count") == 0) {
      if (!ParseInt(value, 1, 100000, &options->count)) {
        return UsageError("--count must be an integer in 1..100000", value);
      }
    } else if (strcmp(flag, "--config") == 0) {
      FILE* file = fopen(value, "r");
      if (file == NULL) {
        return UsageError("--config file cannot be opened", value);
      }
      fclose(file);
      options->config_path = value;
    } else if (strcmp(flag, "--corrupt") == 0) {
      options->corrupt = value;
    } else if (strcmp(flag, "--live") == 0) {
      if (strcmp(value, "1") != 0 && strcmp(value, "0") != 0) {
        return UsageError("--live takes 1 or 0", value);
      }
      options->live = value[0] == '1';
    } else {
      return UsageError("unknown option", flag);
    }
  }
  if (options->domain < 0) {
    return UsageError("--domain is required", NULL);
  }
  if (options->topic == NULL) {
    return UsageError("--topic is required", NULL);
  }
  if (options->corrupt != NULL) {
    static const char* const kGridFields[] = {"header.frame_id", "info.resolution", "data"};
    static const char* const kDisparityFields[] = {"image.encoding", "image.data", "delta_d"};
    const char* const* fields = IsGridMode(options->mode) ? kGridFields : kDisparityFields;
    bool known = false;
    for (int i = 0; i < 3; ++i) {
      known = known || strcmp(options->corrupt, fields[i]) == 0;
    }
    if (!IsSendMode(options->mode)) {
      return UsageError("--corrupt applies to the send modes only", options->corrupt);
    }
    if (!known) {
      return UsageError("--corrupt names no field this mode can corrupt", options->corrupt);
    }
  }
  if (options->count == 0) {
    options->count = options->mode == kModeSendDisparity ? kDefaultDisparityWrites : 1;
  }
  return true;
}

/* ---------------------------------------------------------------- DDS setup */

/* Reports a failed dds_* call; entity handles are negative return codes on
 * failure, so they go through here too. */
static bool DdsOk(dds_return_t rc, const char* what) {
  if (rc >= 0) {
    return true;
  }
  fprintf(stderr, "%s: %s failed: %s (%" PRId32 ")\n", kProgram, what, dds_strretcode(rc), rc);
  return false;
}

/* The ROS 2 "map" and "sensor_data" profiles, with plain XCDR1 as ROS 2 and
 * Fast DDS 2.9 use it. */
static dds_qos_t* CreateQos(PeerMode mode) {
  dds_qos_t* qos = dds_create_qos();
  if (IsGridMode(mode)) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, kReliableMaxBlocking);
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  }
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

static int CreatePeer(const PeerOptions* options, Peer* peer) {
  if (options->config_path != NULL) {
    const size_t size = strlen(options->config_path) + sizeof "file://";
    char* uri = malloc(size);
    if (uri == NULL) {
      fprintf(stderr, "%s: out of memory\n", kProgram);
      return kExitDdsError;
    }
    snprintf(uri, size, "file://%s", options->config_path);
    const dds_entity_t domain = dds_create_domain((dds_domainid_t)options->domain, uri);
    free(uri);
    if (!DdsOk(domain, "dds_create_domain (--config)")) {
      return kExitDdsError;
    }
  }
  peer->participant = dds_create_participant((dds_domainid_t)options->domain, NULL, NULL);
  if (!DdsOk(peer->participant, "dds_create_participant")) {
    return kExitDdsError;
  }

  const dds_topic_descriptor_t* descriptor = IsGridMode(options->mode)
                                                 ? &nav_msgs_msg_dds__OccupancyGrid__desc
                                                 : &stereo_msgs_msg_dds__DisparityImage__desc;
  const char* type_name =
      IsGridMode(options->mode) ? XHMAP_INTEROP_GRID_TYPE_NAME : XHMAP_INTEROP_DISPARITY_TYPE_NAME;
  /* Matching with other vendors goes by this name; a generator that spelled
   * it differently would silently never match. */
  if (strcmp(descriptor->m_typename, type_name) != 0) {
    fprintf(stderr, "%s: generated type name is '%s', expected '%s'\n", kProgram,
            descriptor->m_typename, type_name);
    return kExitDdsError;
  }
  const dds_entity_t topic =
      dds_create_topic(peer->participant, descriptor, options->topic, NULL, NULL);
  if (!DdsOk(topic, "dds_create_topic")) {
    return kExitDdsError;
  }

  dds_qos_t* qos = CreateQos(options->mode);
  if (IsSendMode(options->mode)) {
    peer->endpoint = dds_create_writer(peer->participant, topic, qos, NULL);
  } else {
    peer->endpoint = dds_create_reader(peer->participant, topic, qos, NULL);
  }
  dds_delete_qos(qos);
  if (!DdsOk(peer->endpoint,
             IsSendMode(options->mode) ? "dds_create_writer" : "dds_create_reader")) {
    return kExitDdsError;
  }

  peer->waitset = dds_create_waitset(peer->participant);
  if (!DdsOk(peer->waitset, "dds_create_waitset")) {
    return kExitDdsError;
  }
  if (IsSendMode(options->mode)) {
    if (!DdsOk(dds_set_status_mask(peer->endpoint, DDS_PUBLICATION_MATCHED_STATUS),
               "dds_set_status_mask") ||
        !DdsOk(dds_waitset_attach(peer->waitset, peer->endpoint, peer->endpoint),
               "dds_waitset_attach")) {
      return kExitDdsError;
    }
  } else {
    const dds_entity_t condition = dds_create_readcondition(peer->endpoint, DDS_ANY_STATE);
    if (!DdsOk(condition, "dds_create_readcondition") ||
        !DdsOk(dds_waitset_attach(peer->waitset, condition, condition), "dds_waitset_attach")) {
      return kExitDdsError;
    }
  }
  return kExitOk;
}

static dds_time_t Deadline(double timeout_s) {
  return dds_time() + (dds_duration_t)(timeout_s * 1e9);
}

/* Blocks until at least one reader matches the writer or the deadline passes. */
static int WaitForReader(const Peer* peer, dds_time_t deadline, uint32_t* matched) {
  for (;;) {
    dds_publication_matched_status_t status;
    /* Reading the status also resets its trigger, so the waitset sleeps again. */
    if (!DdsOk(dds_get_publication_matched_status(peer->endpoint, &status),
               "dds_get_publication_matched_status")) {
      return kExitDdsError;
    }
    if (status.current_count > 0) {
      *matched = status.current_count;
      return kExitOk;
    }
    if (dds_time() >= deadline) {
      return kExitTimeout;
    }
    if (!DdsOk(dds_waitset_wait_until(peer->waitset, NULL, 0, deadline),
               "dds_waitset_wait_until")) {
      return kExitDdsError;
    }
  }
}

/* ---------------------------------------------------------------- checking */

static bool ExpectInt(const char* type, const char* field, long long expected, long long got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %lld, got %lld\n", type, field, expected, got);
  return false;
}

/* Exact comparison: both peers start from the same float literal. */
static bool ExpectFloat(const char* type, const char* field, float expected, float got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %.9g, got %.9g\n", type, field, (double)expected, (double)got);
  return false;
}

static bool ExpectDouble(const char* type, const char* field, double expected, double got) {
  if (expected == got) {
    return true;
  }
  printf("MISMATCH %s %s: expected %.17g, got %.17g\n", type, field, expected, got);
  return false;
}

static bool ExpectString(const char* type, const char* field, const char* expected,
                         const char* got) {
  if (got != NULL && strcmp(expected, got) == 0) {
    return true;
  }
  printf("MISMATCH %s %s: expected \"%s\", got %s%s%s\n", type, field, expected,
         got != NULL ? "\"" : "", got != NULL ? got : "(null)", got != NULL ? "\"" : "");
  return false;
}

static bool ExpectHeader(const char* type, const char* prefix,
                         const struct std_msgs_msg_dds__Header_* header, int32_t sec,
                         uint32_t nanosec, const char* frame_id) {
  char field[64];
  snprintf(field, sizeof field, "%sstamp.sec", prefix);
  if (!ExpectInt(type, field, sec, header->stamp.sec)) {
    return false;
  }
  snprintf(field, sizeof field, "%sstamp.nanosec", prefix);
  if (!ExpectInt(type, field, nanosec, header->stamp.nanosec)) {
    return false;
  }
  snprintf(field, sizeof field, "%sframe_id", prefix);
  return ExpectString(type, field, frame_id, header->frame_id);
}

static bool CheckGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid) {
  static const char kType[] = "OccupancyGrid";
  const struct nav_msgs_msg_dds__MapMetaData_* info = &grid->info;
  const struct geometry_msgs_msg_dds__Pose_* origin = &info->origin;
  if (!ExpectHeader(kType, "header.", &grid->header, XHMAP_INTEROP_GRID_STAMP_SEC,
                    XHMAP_INTEROP_GRID_STAMP_NANOSEC, XHMAP_INTEROP_GRID_FRAME_ID) ||
      !ExpectInt(kType, "info.map_load_time.sec", XHMAP_INTEROP_GRID_LOAD_TIME_SEC,
                 info->map_load_time.sec) ||
      !ExpectInt(kType, "info.map_load_time.nanosec", XHMAP_INTEROP_GRID_LOAD_TIME_NANOSEC,
                 info->map_load_time.nanosec) ||
      !ExpectFloat(kType, "info.resolution", XHMAP_INTEROP_GRID_RESOLUTION_M, info->resolution) ||
      !ExpectInt(kType, "info.width", XHMAP_INTEROP_GRID_WIDTH, info->width) ||
      !ExpectInt(kType, "info.height", XHMAP_INTEROP_GRID_HEIGHT, info->height) ||
      !ExpectDouble(kType, "info.origin.position.x", XHMAP_INTEROP_GRID_ORIGIN_X_M,
                    origin->position.x) ||
      !ExpectDouble(kType, "info.origin.position.y", XHMAP_INTEROP_GRID_ORIGIN_Y_M,
                    origin->position.y) ||
      !ExpectDouble(kType, "info.origin.position.z", XHMAP_INTEROP_GRID_ORIGIN_Z_M,
                    origin->position.z) ||
      !ExpectDouble(kType, "info.origin.orientation.x", XHMAP_INTEROP_GRID_ORIGIN_QX,
                    origin->orientation.x) ||
      !ExpectDouble(kType, "info.origin.orientation.y", XHMAP_INTEROP_GRID_ORIGIN_QY,
                    origin->orientation.y) ||
      !ExpectDouble(kType, "info.origin.orientation.z", XHMAP_INTEROP_GRID_ORIGIN_QZ,
                    origin->orientation.z) ||
      !ExpectDouble(kType, "info.origin.orientation.w", XHMAP_INTEROP_GRID_ORIGIN_QW,
                    origin->orientation.w) ||
      !ExpectInt(kType, "data.length", XHMAP_INTEROP_GRID_CELLS, grid->data._length)) {
    return false;
  }
  for (uint32_t i = 0; i < XHMAP_INTEROP_GRID_CELLS; ++i) {
    const int8_t got = (int8_t)grid->data._buffer[i];
    const int8_t expected = xhmap_interop_grid_value(i);
    if (got != expected) {
      char field[32];
      snprintf(field, sizeof field, "data[%" PRIu32 "]", i);
      return ExpectInt(kType, field, expected, got);
    }
  }
  return true;
}

static bool CheckDisparity(const stereo_msgs_msg_dds__DisparityImage_* disparity) {
  static const char kType[] = "DisparityImage";
  const struct sensor_msgs_msg_dds__Image_* image = &disparity->image;
  const struct sensor_msgs_msg_dds__RegionOfInterest_* roi = &disparity->valid_window;
  if (!ExpectHeader(kType, "header.", &disparity->header, XHMAP_INTEROP_DISPARITY_STAMP_SEC,
                    XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC, XHMAP_INTEROP_DISPARITY_FRAME_ID) ||
      !ExpectHeader(kType, "image.header.", &image->header, XHMAP_INTEROP_DISPARITY_STAMP_SEC,
                    XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC, XHMAP_INTEROP_DISPARITY_FRAME_ID) ||
      !ExpectInt(kType, "image.height", XHMAP_INTEROP_DISPARITY_HEIGHT, image->height) ||
      !ExpectInt(kType, "image.width", XHMAP_INTEROP_DISPARITY_WIDTH, image->width) ||
      !ExpectString(kType, "image.encoding", XHMAP_INTEROP_DISPARITY_ENCODING, image->encoding) ||
      !ExpectInt(kType, "image.is_bigendian", XHMAP_INTEROP_DISPARITY_IS_BIGENDIAN,
                 image->is_bigendian) ||
      !ExpectInt(kType, "image.step", XHMAP_INTEROP_DISPARITY_STEP, image->step) ||
      !ExpectInt(kType, "image.data.length", XHMAP_INTEROP_DISPARITY_DATA_BYTES,
                 image->data._length) ||
      !ExpectFloat(kType, "f", XHMAP_INTEROP_DISPARITY_F_PX, disparity->f) ||
      !ExpectFloat(kType, "t", XHMAP_INTEROP_DISPARITY_T_M, disparity->t) ||
      !ExpectInt(kType, "valid_window.x_offset", XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET,
                 roi->x_offset) ||
      !ExpectInt(kType, "valid_window.y_offset", XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET,
                 roi->y_offset) ||
      !ExpectInt(kType, "valid_window.height", XHMAP_INTEROP_DISPARITY_ROI_HEIGHT, roi->height) ||
      !ExpectInt(kType, "valid_window.width", XHMAP_INTEROP_DISPARITY_ROI_WIDTH, roi->width) ||
      !ExpectInt(kType, "valid_window.do_rectify", XHMAP_INTEROP_DISPARITY_ROI_DO_RECTIFY,
                 roi->do_rectify) ||
      !ExpectFloat(kType, "min_disparity", XHMAP_INTEROP_DISPARITY_MIN_PX,
                   disparity->min_disparity) ||
      !ExpectFloat(kType, "max_disparity", XHMAP_INTEROP_DISPARITY_MAX_PX,
                   disparity->max_disparity) ||
      !ExpectFloat(kType, "delta_d", XHMAP_INTEROP_DISPARITY_DELTA_D_PX, disparity->delta_d)) {
    return false;
  }
  for (uint32_t v = 0; v < XHMAP_INTEROP_DISPARITY_HEIGHT; ++v) {
    const uint8_t* row = image->data._buffer + v * XHMAP_INTEROP_DISPARITY_STEP;
    for (uint32_t u = 0; u < XHMAP_INTEROP_DISPARITY_WIDTH; ++u) {
      const float got = xhmap_interop_load_float_le(row + u * 4u);
      const float expected = xhmap_interop_disparity_value(u, v);
      if (got != expected) {
        char field[48];
        snprintf(field, sizeof field, "image.data(u=%" PRIu32 ", v=%" PRIu32 ")", u, v);
        return ExpectFloat(kType, field, expected, got);
      }
    }
  }
  return true;
}

static void PrintGridOk(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic,
                        int32_t count) {
  printf("OK OccupancyGrid %" PRIu32 "x%" PRIu32 " frame_id %s stamp %" PRId32 ".%09" PRIu32
         " resolution %.9g cells %" PRIu32 " on %s (%d sample(s) checked)\n",
         grid->info.width, grid->info.height, grid->header.frame_id, grid->header.stamp.sec,
         grid->header.stamp.nanosec, (double)grid->info.resolution, grid->data._length, topic,
         (int)count);
}

static void PrintDisparityOk(const stereo_msgs_msg_dds__DisparityImage_* disparity,
                             const char* topic, int32_t count) {
  printf("OK DisparityImage %" PRIu32 "x%" PRIu32 " %s frame_id %s stamp %" PRId32 ".%09" PRIu32
         " f %.9g t %.9g bytes %" PRIu32 " on %s (%d sample(s) checked)\n",
         disparity->image.width, disparity->image.height, disparity->image.encoding,
         disparity->header.frame_id, disparity->header.stamp.sec, disparity->header.stamp.nanosec,
         (double)disparity->f, (double)disparity->t, disparity->image.data._length, topic,
         (int)count);
}

/* ---------------------------------------------------------------- modes */

/* The rules Nav2 applies to a grid it is given, plus "shows something":
 * at least one free and one occupied cell. Prints the verdict. */
static bool CheckLiveGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic) {
  const uint64_t cells = (uint64_t)grid->info.width * grid->info.height;
  if (grid->header.frame_id == NULL || grid->header.frame_id[0] == '\0') {
    printf("MISMATCH OccupancyGrid header.frame_id: empty\n");
    return false;
  }
  if (cells == 0 || grid->data._length != cells) {
    printf("MISMATCH OccupancyGrid data: %" PRIu32 " cells for %" PRIu32 "x%" PRIu32 "\n",
           grid->data._length, grid->info.width, grid->info.height);
    return false;
  }
  if (!(grid->info.resolution > 0.0f) || grid->info.origin.orientation.w != 1.0) {
    printf("MISMATCH OccupancyGrid info: resolution %g, origin w %g\n",
           (double)grid->info.resolution, grid->info.origin.orientation.w);
    return false;
  }
  uint32_t free_cells = 0;
  uint32_t occupied = 0;
  for (uint32_t i = 0; i < grid->data._length; ++i) {
    const int8_t v = (int8_t)grid->data._buffer[i];
    if (v < -1 || v > 100) {
      printf("MISMATCH OccupancyGrid data[%" PRIu32 "]: %d outside -1..100\n", i, (int)v);
      return false;
    }
    free_cells += v == 0;
    occupied += v >= 50;
  }
  if (free_cells == 0 || occupied == 0) {
    printf("MISMATCH OccupancyGrid data: %" PRIu32 " free and %" PRIu32 " occupied cells\n",
           free_cells, occupied);
    return false;
  }
  printf("OK OccupancyGrid %" PRIu32 "x%" PRIu32 " live frame=%s free=%" PRIu32 " occupied=%" PRIu32
         " on %s\n",
         grid->info.width, grid->info.height, grid->header.frame_id, free_cells, occupied, topic);
  return true;
}

static int Receive(const PeerOptions* options, const Peer* peer) {
  printf("READY %s reader on %s\n", TypeLabel(options->mode), options->topic);
  const dds_time_t deadline = Deadline(options->timeout_s);
  int32_t checked = 0;
  while (checked < options->count) {
    void* samples[1] = {NULL};
    dds_sample_info_t info;
    /* A NULL buffer makes dds_take loan the sample; the loan is returned below. */
    const dds_return_t taken = dds_take(peer->endpoint, samples, &info, 1, 1);
    if (!DdsOk(taken, "dds_take")) {
      return kExitDdsError;
    }
    if (taken == 0) {
      if (dds_time() >= deadline) {
        dds_subscription_matched_status_t status;
        const dds_return_t rc = dds_get_subscription_matched_status(peer->endpoint, &status);
        printf("TIMEOUT %s: %d of %d sample(s) on %s within %g s (matched writers: %s%" PRIu32
               ")\n",
               TypeLabel(options->mode), (int)checked, (int)options->count, options->topic,
               options->timeout_s, rc < 0 ? "unknown " : "", rc < 0 ? 0u : status.current_count);
        return kExitTimeout;
      }
      if (!DdsOk(dds_waitset_wait_until(peer->waitset, NULL, 0, deadline),
                 "dds_waitset_wait_until")) {
        return kExitDdsError;
      }
      continue;
    }
    int verdict = kExitOk;
    /* Samples without valid data only signal a state change (e.g. the writer left). */
    if (info.valid_data) {
      ++checked;
      const bool last = checked == options->count;
      if (IsGridMode(options->mode)) {
        const nav_msgs_msg_dds__OccupancyGrid_* grid = samples[0];
        if (options->live) {
          if (!CheckLiveGrid(grid, options->topic)) verdict = kExitMismatch;
        } else if (!CheckGrid(grid)) {
          verdict = kExitMismatch;
        } else if (last) {
          PrintGridOk(grid, options->topic, checked);
        }
      } else {
        const stereo_msgs_msg_dds__DisparityImage_* disparity = samples[0];
        if (!CheckDisparity(disparity)) {
          verdict = kExitMismatch;
        } else if (last) {
          PrintDisparityOk(disparity, options->topic, checked);
        }
      }
    }
    if (!DdsOk(dds_return_loan(peer->endpoint, samples, taken), "dds_return_loan")) {
      return kExitDdsError;
    }
    if (verdict != kExitOk) {
      return verdict;
    }
  }
  return kExitOk;
}

static void FillGrid(nav_msgs_msg_dds__OccupancyGrid_* grid, char* frame_id, uint8_t* cells) {
  memset(grid, 0, sizeof *grid);
  grid->header.stamp.sec = XHMAP_INTEROP_GRID_STAMP_SEC;
  grid->header.stamp.nanosec = XHMAP_INTEROP_GRID_STAMP_NANOSEC;
  grid->header.frame_id = frame_id;
  grid->info.map_load_time.sec = XHMAP_INTEROP_GRID_LOAD_TIME_SEC;
  grid->info.map_load_time.nanosec = XHMAP_INTEROP_GRID_LOAD_TIME_NANOSEC;
  grid->info.resolution = XHMAP_INTEROP_GRID_RESOLUTION_M;
  grid->info.width = XHMAP_INTEROP_GRID_WIDTH;
  grid->info.height = XHMAP_INTEROP_GRID_HEIGHT;
  grid->info.origin.position.x = XHMAP_INTEROP_GRID_ORIGIN_X_M;
  grid->info.origin.position.y = XHMAP_INTEROP_GRID_ORIGIN_Y_M;
  grid->info.origin.position.z = XHMAP_INTEROP_GRID_ORIGIN_Z_M;
  grid->info.origin.orientation.x = XHMAP_INTEROP_GRID_ORIGIN_QX;
  grid->info.origin.orientation.y = XHMAP_INTEROP_GRID_ORIGIN_QY;
  grid->info.origin.orientation.z = XHMAP_INTEROP_GRID_ORIGIN_QZ;
  grid->info.origin.orientation.w = XHMAP_INTEROP_GRID_ORIGIN_QW;
  for (uint32_t i = 0; i < XHMAP_INTEROP_GRID_CELLS; ++i) {
    cells[i] = (uint8_t)xhmap_interop_grid_value(i);
  }
  grid->data._buffer = cells;
  grid->data._length = XHMAP_INTEROP_GRID_CELLS;
  grid->data._maximum = XHMAP_INTEROP_GRID_CELLS;
  grid->data._release = false;
}

/* Moves one field of a filled grid off the pattern (see --corrupt). */
static void CorruptGrid(nav_msgs_msg_dds__OccupancyGrid_* grid, const char* field) {
  if (strcmp(field, "header.frame_id") == 0) {
    grid->header.frame_id[0] = 'B';
  } else if (strcmp(field, "info.resolution") == 0) {
    grid->info.resolution = 0.06f;
  } else if (strcmp(field, "data") == 0) {
    grid->data._buffer[5] = (uint8_t)(xhmap_interop_grid_value(5) + 1);
  }
}

static void FillDisparity(stereo_msgs_msg_dds__DisparityImage_* disparity, char* frame_id,
                          char* encoding, uint8_t* pixels) {
  memset(disparity, 0, sizeof *disparity);
  disparity->header.stamp.sec = XHMAP_INTEROP_DISPARITY_STAMP_SEC;
  disparity->header.stamp.nanosec = XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC;
  disparity->header.frame_id = frame_id;
  disparity->image.header = disparity->header;
  disparity->image.height = XHMAP_INTEROP_DISPARITY_HEIGHT;
  disparity->image.width = XHMAP_INTEROP_DISPARITY_WIDTH;
  disparity->image.encoding = encoding;
  disparity->image.is_bigendian = XHMAP_INTEROP_DISPARITY_IS_BIGENDIAN;
  disparity->image.step = XHMAP_INTEROP_DISPARITY_STEP;
  xhmap_interop_fill_disparity_data(pixels);
  disparity->image.data._buffer = pixels;
  disparity->image.data._length = XHMAP_INTEROP_DISPARITY_DATA_BYTES;
  disparity->image.data._maximum = XHMAP_INTEROP_DISPARITY_DATA_BYTES;
  disparity->image.data._release = false;
  disparity->f = XHMAP_INTEROP_DISPARITY_F_PX;
  disparity->t = XHMAP_INTEROP_DISPARITY_T_M;
  disparity->valid_window.x_offset = XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET;
  disparity->valid_window.y_offset = XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET;
  disparity->valid_window.height = XHMAP_INTEROP_DISPARITY_ROI_HEIGHT;
  disparity->valid_window.width = XHMAP_INTEROP_DISPARITY_ROI_WIDTH;
  disparity->valid_window.do_rectify = XHMAP_INTEROP_DISPARITY_ROI_DO_RECTIFY;
  disparity->min_disparity = XHMAP_INTEROP_DISPARITY_MIN_PX;
  disparity->max_disparity = XHMAP_INTEROP_DISPARITY_MAX_PX;
  disparity->delta_d = XHMAP_INTEROP_DISPARITY_DELTA_D_PX;
}

/* Moves one field of a filled disparity image off the pattern (see --corrupt). */
static void CorruptDisparity(stereo_msgs_msg_dds__DisparityImage_* disparity, const char* field) {
  if (strcmp(field, "image.encoding") == 0) {
    disparity->image.encoding[4] = '2';
  } else if (strcmp(field, "image.data") == 0) {
    const uint32_t u = 100;
    const uint32_t v = 200;
    xhmap_interop_store_float_le(
        disparity->image.data._buffer + v * XHMAP_INTEROP_DISPARITY_STEP + u * 4u,
        xhmap_interop_disparity_value(u, v) + 0.125f);
  } else if (strcmp(field, "delta_d") == 0) {
    disparity->delta_d = 0.25f;
  }
}

/* Writes first, then waits for a reader: a reader that joins later must get
 * the grid from the writer's transient-local history. */
static int SendGrid(const PeerOptions* options, const Peer* peer) {
  const dds_time_t deadline = Deadline(options->timeout_s);
  char frame_id[] = XHMAP_INTEROP_GRID_FRAME_ID;
  uint8_t cells[XHMAP_INTEROP_GRID_CELLS];
  nav_msgs_msg_dds__OccupancyGrid_ grid;
  FillGrid(&grid, frame_id, cells);
  if (options->corrupt != NULL) {
    CorruptGrid(&grid, options->corrupt);
  }
  for (int32_t i = 0; i < options->count; ++i) {
    if (!DdsOk(dds_write(peer->endpoint, &grid), "dds_write")) {
      return kExitDdsError;
    }
  }
  printf("WROTE OccupancyGrid %ux%u x%d on %s\n", XHMAP_INTEROP_GRID_WIDTH,
         XHMAP_INTEROP_GRID_HEIGHT, (int)options->count, options->topic);

  uint32_t matched = 0;
  const int status = WaitForReader(peer, deadline, &matched);
  if (status == kExitTimeout) {
    printf("TIMEOUT no OccupancyGrid reader matched on %s within %g s\n", options->topic,
           options->timeout_s);
  }
  if (status != kExitOk) {
    return status;
  }
  printf("MATCHED %" PRIu32 " reader(s) on %s\n", matched, options->topic);
  const dds_duration_t remaining = deadline - dds_time();
  const dds_return_t acked = dds_wait_for_acks(peer->endpoint, remaining > 0 ? remaining : 0);
  if (acked == DDS_RETCODE_TIMEOUT) {
    printf("TIMEOUT matched reader(s) on %s did not acknowledge within %g s\n", options->topic,
           options->timeout_s);
    return kExitTimeout;
  }
  if (!DdsOk(acked, "dds_wait_for_acks")) {
    return kExitDdsError;
  }
  printf("ACKED OccupancyGrid on %s\n", options->topic);
  dds_sleepfor(kLinger);
  return kExitOk;
}

static int SendDisparity(const PeerOptions* options, const Peer* peer) {
  const dds_time_t deadline = Deadline(options->timeout_s);
  uint32_t matched = 0;
  const int status = WaitForReader(peer, deadline, &matched);
  if (status == kExitTimeout) {
    printf("TIMEOUT no DisparityImage reader matched on %s within %g s\n", options->topic,
           options->timeout_s);
  }
  if (status != kExitOk) {
    return status;
  }
  printf("MATCHED %" PRIu32 " reader(s) on %s\n", matched, options->topic);

  uint8_t* pixels = malloc(XHMAP_INTEROP_DISPARITY_DATA_BYTES);
  if (pixels == NULL) {
    fprintf(stderr, "%s: out of memory for the disparity image\n", kProgram);
    return kExitDdsError;
  }
  char frame_id[] = XHMAP_INTEROP_DISPARITY_FRAME_ID;
  char encoding[] = XHMAP_INTEROP_DISPARITY_ENCODING;
  stereo_msgs_msg_dds__DisparityImage_ disparity;
  FillDisparity(&disparity, frame_id, encoding, pixels);
  if (options->corrupt != NULL) {
    CorruptDisparity(&disparity, options->corrupt);
  }
  int result = kExitOk;
  for (int32_t i = 0; i < options->count; ++i) {
    if (i > 0) {
      dds_sleepfor(kDisparityPeriod);
    }
    if (!DdsOk(dds_write(peer->endpoint, &disparity), "dds_write")) {
      result = kExitDdsError;
      break;
    }
  }
  free(pixels);
  if (result != kExitOk) {
    return result;
  }
  printf("WROTE DisparityImage %ux%u x%d on %s\n", XHMAP_INTEROP_DISPARITY_WIDTH,
         XHMAP_INTEROP_DISPARITY_HEIGHT, (int)options->count, options->topic);
  dds_sleepfor(kLinger);
  return kExitOk;
}

int main(int argc, char** argv) {
  /* One line per event, visible at once to a parent reading a pipe. */
  setvbuf(stdout, NULL, _IOLBF, 0);
  PeerOptions options;
  if (!ParseArgs(argc, argv, &options)) {
    return kExitUsage;
  }
  Peer peer = {0, 0, 0};
  int result = CreatePeer(&options, &peer);
  if (result == kExitOk) {
    switch (options.mode) {
      case kModeSendGrid:
        result = SendGrid(&options, &peer);
        break;
      case kModeSendDisparity:
        result = SendDisparity(&options, &peer);
        break;
      case kModeRecvGrid:
      case kModeRecvDisparity:
        result = Receive(&options, &peer);
        break;
    }
  }
  /* Deletes every entity this process created, domains included. */
  if (!DdsOk(dds_delete(DDS_CYCLONEDDS_HANDLE), "dds_delete") && result == kExitOk) {
    result = kExitDdsError;
  }
  return result;
}
