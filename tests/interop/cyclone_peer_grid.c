/* The grid modes of the Cyclone DDS interop peer: OccupancyGrid samples with
 * the "map" QoS, built from and checked against interop_pattern.h. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "tests/interop/cyclone_peer.h"
#include "tests/interop/interop_pattern.h"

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

bool CheckGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid) {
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

void PrintGridOk(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic, int32_t count) {
  printf("OK OccupancyGrid %" PRIu32 "x%" PRIu32 " frame_id %s stamp %" PRId32 ".%09" PRIu32
         " resolution %.9g cells %" PRIu32 " on %s (%d sample(s) checked)\n",
         grid->info.width, grid->info.height, grid->header.frame_id, grid->header.stamp.sec,
         grid->header.stamp.nanosec, (double)grid->info.resolution, grid->data._length, topic,
         (int)count);
}

bool CheckLiveGrid(const nav_msgs_msg_dds__OccupancyGrid_* grid, const char* topic) {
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

int SendGrid(const PeerOptions* options, const Peer* peer) {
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

  const int status = WaitForReader(options, peer, deadline);
  if (status != kExitOk) {
    return status;
  }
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
