/* The disparity modes of the Cyclone DDS interop peer: DisparityImage
 * samples with the "sensor_data" QoS, built from and checked against
 * interop_pattern.h. */
#include <inttypes.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/interop/cyclone_peer.h"
#include "tests/interop/interop_pattern.h"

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

bool CheckDisparity(const stereo_msgs_msg_dds__DisparityImage_* disparity) {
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

void PrintDisparityOk(const stereo_msgs_msg_dds__DisparityImage_* disparity, const char* topic,
                      int32_t count) {
  printf("OK DisparityImage %" PRIu32 "x%" PRIu32 " %s frame_id %s stamp %" PRId32 ".%09" PRIu32
         " f %.9g t %.9g bytes %" PRIu32 " on %s (%d sample(s) checked)\n",
         disparity->image.width, disparity->image.height, disparity->image.encoding,
         disparity->header.frame_id, disparity->header.stamp.sec, disparity->header.stamp.nanosec,
         (double)disparity->f, (double)disparity->t, disparity->image.data._length, topic,
         (int)count);
}

int SendDisparity(const PeerOptions* options, const Peer* peer) {
  const dds_time_t deadline = Deadline(options->timeout_s);
  const int status = WaitForReader(options, peer, deadline);
  if (status != kExitOk) {
    return status;
  }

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
  const dds_duration_t period = (dds_duration_t)(1e9 / options->rate_hz);
  const dds_time_t start = dds_time();
  for (int32_t i = 0; i < options->count; ++i) {
    const dds_duration_t wait = start + i * period - dds_time();
    if (wait > 0) {
      dds_sleepfor(wait);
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
  printf("WROTE DisparityImage %ux%u x%d at %.6g Hz in %.3f s on %s\n",
         XHMAP_INTEROP_DISPARITY_WIDTH, XHMAP_INTEROP_DISPARITY_HEIGHT, (int)options->count,
         options->rate_hz, (double)(dds_time() - start) * 1e-9, options->topic);
  dds_sleepfor(kLinger);
  return kExitOk;
}
