/* The deterministic samples every interop peer writes and checks.
 *
 * Plain C99, usable from C and C++, with no DDS vendor in it: a Fast DDS peer
 * and a Cyclone DDS peer both build their samples from these constants and
 * compare what they receive field by field against them. Floats and doubles
 * are compared exactly: both sides start from the same literals, so the bits
 * on the wire must match.
 */
#ifndef XHMAP_TESTS_INTEROP_INTEROP_PATTERN_H_
#define XHMAP_TESTS_INTEROP_INTEROP_PATTERN_H_

#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* nav_msgs/OccupancyGrid, published with the "map" QoS. */
#define XHMAP_INTEROP_GRID_TYPE_NAME "nav_msgs::msg::dds_::OccupancyGrid_"
#define XHMAP_INTEROP_GRID_STAMP_SEC 1234
#define XHMAP_INTEROP_GRID_STAMP_NANOSEC 567890u
#define XHMAP_INTEROP_GRID_FRAME_ID "base_link"
#define XHMAP_INTEROP_GRID_LOAD_TIME_SEC 1200
#define XHMAP_INTEROP_GRID_LOAD_TIME_NANOSEC 1u
#define XHMAP_INTEROP_GRID_RESOLUTION_M 0.05f /* [m/cell] */
#define XHMAP_INTEROP_GRID_WIDTH 37u          /* [cells] */
#define XHMAP_INTEROP_GRID_HEIGHT 23u         /* [cells] */
#define XHMAP_INTEROP_GRID_ORIGIN_X_M (-0.5)
#define XHMAP_INTEROP_GRID_ORIGIN_Y_M (-0.6)
#define XHMAP_INTEROP_GRID_ORIGIN_Z_M 0.0
#define XHMAP_INTEROP_GRID_ORIGIN_QX 0.0
#define XHMAP_INTEROP_GRID_ORIGIN_QY 0.0
#define XHMAP_INTEROP_GRID_ORIGIN_QZ 0.0
#define XHMAP_INTEROP_GRID_ORIGIN_QW 1.0
#define XHMAP_INTEROP_GRID_CELLS (XHMAP_INTEROP_GRID_WIDTH * XHMAP_INTEROP_GRID_HEIGHT)

/* Cell i (row-major) of the grid: cycles through -1..100, so unknown, free
 * and every occupancy value appear. Carried as an octet on the wire. */
static inline int8_t xhmap_interop_grid_value(uint32_t i) {
  return (int8_t)((int32_t)((i * 7u) % 102u) - 1);
}

/* stereo_msgs/DisparityImage, published with the "sensor_data" QoS. The outer
 * header and image.header are equal. */
#define XHMAP_INTEROP_DISPARITY_TYPE_NAME "stereo_msgs::msg::dds_::DisparityImage_"
#define XHMAP_INTEROP_DISPARITY_STAMP_SEC 42
#define XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC 4242u
#define XHMAP_INTEROP_DISPARITY_FRAME_ID "stereo_left"
#define XHMAP_INTEROP_DISPARITY_HEIGHT 480u /* [rows] */
#define XHMAP_INTEROP_DISPARITY_WIDTH 640u  /* [columns] */
#define XHMAP_INTEROP_DISPARITY_ENCODING "32FC1"
#define XHMAP_INTEROP_DISPARITY_IS_BIGENDIAN 0u
#define XHMAP_INTEROP_DISPARITY_STEP 2560u /* [bytes per row] = 4 * width */
#define XHMAP_INTEROP_DISPARITY_DATA_BYTES \
  (XHMAP_INTEROP_DISPARITY_STEP * XHMAP_INTEROP_DISPARITY_HEIGHT)
#define XHMAP_INTEROP_DISPARITY_F_PX 486.0f
#define XHMAP_INTEROP_DISPARITY_T_M 0.12f
#define XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET 8u
#define XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET 4u
#define XHMAP_INTEROP_DISPARITY_ROI_HEIGHT 472u
#define XHMAP_INTEROP_DISPARITY_ROI_WIDTH 624u
#define XHMAP_INTEROP_DISPARITY_ROI_DO_RECTIFY 0
#define XHMAP_INTEROP_DISPARITY_MIN_PX 0.0f
#define XHMAP_INTEROP_DISPARITY_MAX_PX 80.0f
#define XHMAP_INTEROP_DISPARITY_DELTA_D_PX 0.125f

/* Disparity [px] at column u, row v: multiples of 1/8 in [0, 80), exactly
 * representable as float. */
static inline float xhmap_interop_disparity_value(uint32_t u, uint32_t v) {
  return (float)((u * 3u + v * 5u) % 640u) / 8.0f;
}

/* Writes a float as 4 little-endian bytes (the 32FC1 image data with
 * is_bigendian 0), whatever the host byte order. */
static inline void xhmap_interop_store_float_le(uint8_t* dst, float value) {
  uint32_t bits;
  memcpy(&bits, &value, sizeof bits);
  dst[0] = (uint8_t)(bits & 0xffu);
  dst[1] = (uint8_t)((bits >> 8) & 0xffu);
  dst[2] = (uint8_t)((bits >> 16) & 0xffu);
  dst[3] = (uint8_t)((bits >> 24) & 0xffu);
}

/* Reads a float from 4 little-endian bytes. */
static inline float xhmap_interop_load_float_le(const uint8_t* src) {
  const uint32_t bits = (uint32_t)src[0] | ((uint32_t)src[1] << 8) | ((uint32_t)src[2] << 16) |
                        ((uint32_t)src[3] << 24);
  float value;
  memcpy(&value, &bits, sizeof value);
  return value;
}

/* Fills the whole image data buffer (XHMAP_INTEROP_DISPARITY_DATA_BYTES). */
static inline void xhmap_interop_fill_disparity_data(uint8_t* data) {
  uint32_t u;
  uint32_t v;
  for (v = 0; v < XHMAP_INTEROP_DISPARITY_HEIGHT; ++v) {
    for (u = 0; u < XHMAP_INTEROP_DISPARITY_WIDTH; ++u) {
      xhmap_interop_store_float_le(data + v * XHMAP_INTEROP_DISPARITY_STEP + u * 4u,
                                   xhmap_interop_disparity_value(u, v));
    }
  }
}

#ifdef __cplusplus
}
#endif

#endif /* XHMAP_TESTS_INTEROP_INTEROP_PATTERN_H_ */
