#ifndef XHMAP_XH_XH_STAGE_H_
#define XHMAP_XH_XH_STAGE_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/floor_removal.h"
#include "services/obstacle/xh/height_band.h"
#include "services/obstacle/xh/roll_compensation.h"
#include "services/obstacle/xh/xh_map.h"

namespace xhmap::xh {

// Everything the XH stage (roll compensation, floor removal, height band,
// histogram) needs for one frame.
struct XhStageParams {
  XhMapLayout layout;  // for the frame's width
  bool floor_enabled = true;
  FloorBand floor;  // already moved to the frame's pitch
  // When set, the floor row by row (a ground profile, one entry per row of
  // the compensated frame) instead of 'floor'; owned by the caller.
  const FloorRows* floor_rows = nullptr;
  MetricBand metric;
  int first_row = 0;  // rows of the compensated frame above it are not used
  bool rotate = false;
  ImageRotation rotation;
};

// Pixel counts over the used rows of the compensated frame. Every valid
// pixel is counted in exactly one of floor, band, out of range, accepted.
struct XhStageStats {
  int first_row = 0;
  std::int64_t valid_pixels = 0;         // finite disparity > 0
  std::int64_t floor_pixels = 0;         // removed as floor
  std::int64_t band_pixels = 0;          // in range, removed by the metric band
  std::int64_t out_of_range_pixels = 0;  // not floor, outside the XH-map range
  std::int64_t accepted_pixels = 0;      // counted in the XH-map
};

// XhStage's row kernel sets, one per instruction set; every set gives the
// same XH-map and counts.
enum class Kernels {
  kBest,      // the fastest set this CPU runs (AVX-512 or AVX2: measured)
  kAvx512,    // AVX-512 F, BW, VL and DQ (x86-64)
  kAvx2,      // AVX2 and BMI (x86-64)
  kSse2,      // the x86-64 baseline
  kPortable,  // plain loops, on every CPU
};

// The set a request gets on this CPU: the fastest set it runs that is not
// faster than 'requested'. Each set needs what the slower ones need, so a
// set the CPU lacks gets the CPU's fastest. kBest: the fastest it runs,
// except that with AVX-512 the first kBest request times the AVX-512 and
// AVX2 sets (a few milliseconds) and takes AVX-512 only when it is
// clearly faster.
Kernels ResolveKernels(Kernels requested);

// The sets this CPU runs, fastest first; kPortable is always last.
std::vector<Kernels> SupportedKernels();

// "best", "avx512", "avx2", "sse2" or "portable".
const char* KernelsName(Kernels kernels);

namespace internal {
// Kernels::kBest between two sets the CPU runs, 'wide' using wider
// vectors (AVX-512 against AVX2): 'wide' only when its time is below
// kWideWinsBelow of the narrow set's, so that a measurement within its
// noise keeps the narrow set.
constexpr double kWideWinsBelow = 0.97;
Kernels PickFaster(Kernels wide, double wide_us, Kernels narrow, double narrow_us);
// PickFaster on the times of XhStage::Run with each set on a 640x480
// float and an 8-bit frame (the sets take turns, each keeps its fastest
// run); a few milliseconds (xh_kernel_choice.cpp).
Kernels MeasureFaster(Kernels wide, Kernels narrow);

// Valid and in-range (not floor) pixels seen by the row kernels.
struct RowCounts {
  std::int64_t valid = 0;
  std::int64_t in_range = 0;
};

// A 32-pixel chunk with kept pixels, for the AVX2 and AVX-512 kernels'
// second pass over a row: its 32 slots, then slots[kNoSlot] = 255 (no slot has that
// value; an empty mask's _tzcnt_u32 is 32 and indexes it), and the mask of
// the kept pixels.
struct alignas(64) KeptChunk {
  static constexpr int kNoSlot = 32;
  KeptChunk() { slots[kNoSlot] = 255; }
  std::uint8_t slots[kNoSlot + 1] = {};
  std::uint32_t mask = 0;
  int chunk = 0;
};

struct RowKernels;
}  // namespace internal

// The fast implementation: one pass over the disparity image per frame.
// The floor band and the metric band become per-row disparity intervals;
// rows above first_row are never read. Roll is compensated one row at a
// time into a small buffer, sampling exactly as CompensateRoll does, so no
// rotated image is made and the result equals the reference stages'.
// Buffers are kept between frames: after the first frame of a size, Run
// does not allocate.
class XhStage {
 public:
  // Runs the row kernels ResolveKernels(kernels) gives.
  explicit XhStage(Kernels kernels = Kernels::kBest);

  // The set in use (never kBest).
  Kernels kernels() const;

  // 'disparity' is CV_32FC1 or CV_8UC1 (0, negative, NaN and Inf are no
  // match) with params.layout.image_width() columns and at most 65535 rows.
  // Resets 'map' to params.layout and fills it and 'stats'.
  void Run(const cv::Mat& disparity, const XhStageParams& params, XhMap& map, XhStageStats& stats);

 private:
  // Classifies and histograms the used rows, upright or roll compensated.
  template <typename T>
  void RunRows(const cv::Mat& disparity, const XhStageParams& params, bool rotate, XhMap& map,
               XhStageStats& stats, internal::RowCounts& counts);
  void Prepare(const XhMapLayout& layout, int rows, int levels);
  // Moves the per (band, level) sums into 'map' and zeroes them.
  void Reduce(bool integer_levels, XhMap& map);

  const internal::RowKernels* row_kernels_;
  int width_ = 0;
  int bands_ = 0;
  int levels_ = 0;        // kept-pixel levels; slot value 'levels_' is the reject
  int level_offset_ = 0;  // 8-bit input: disparity of level 0
  std::vector<int> bin_of_level_;
  std::vector<std::uint8_t> slot_;
  std::vector<float> compensated_row_;       // one roll-compensated row (float or bytes)
  std::vector<int> segment_steps_;           // where that row's source row or column offset steps
  std::vector<float> zero_row_;              // zeros: what pixels outside the frame sample
  std::vector<float> last_row_;              // padded copy of the frame's last row
  std::vector<const void*> row_table_;       // start of each source row, zeros around
  std::vector<std::uint16_t> floor_column_;  // floor pixels per column
  // Whole 32-column chunks (every band begins at a multiple of 32): floor
  // pixels per chunk, and each chunk's band and offset in it.
  bool whole_chunks_ = false;
  std::vector<std::uint32_t> floor_chunk_;
  std::vector<std::uint8_t> chunk_band_;
  std::vector<std::uint16_t> chunk_offset_;
  std::vector<internal::KeptChunk> kept_chunks_;  // a row's chunks with kept pixels
  std::vector<int> floor_bin_of_row_;
  std::vector<int> band_begin_;
  std::vector<std::uint32_t> cell_count_;   // [band * levels + level]
  std::vector<std::uint64_t> cell_offset_;  // sum of (u - band begin)
  std::vector<double> cell_disparity_;      // sum of d (float input)
  std::vector<std::uint16_t> lane_count_;   // [cell * 32 + lane] (AVX-512 kernels)
};

}  // namespace xhmap::xh

#endif  // XHMAP_XH_XH_STAGE_H_
