#include "services/obstacle/xh/xh_stage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "services/obstacle/xh/xh_stage_internal.h"

namespace xhmap::xh {
namespace {

using internal::CellSums;
using internal::ChunkWork;
using internal::kFloatInf;
using internal::kFloatMax;
using internal::RowCounts;
using internal::RowSampler;
using internal::UprightRowF32;
using internal::UprightRowU8;

constexpr int kMaxRows = 65535;     // per-column counters are 16 bit
constexpr int kMaxColumns = 32767;  // keeps column sums of a row well inside int
constexpr double kHalfPi = 1.57079632679489661923;

// The next float above / below a finite f, by its bits (no library call:
// these run for every row).
float NextUp(float f) {
  if (f == 0.0f) return std::numeric_limits<float>::denorm_min();
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  bits = f > 0.0f ? bits + 1 : bits - 1;
  std::memcpy(&f, &bits, sizeof bits);
  return f;
}
float NextDown(float f) { return -NextUp(-f); }

// Smallest float f with f >= t, so that for any float d: d >= t <=> d >= f.
float FloatAtLeast(double t) {
  if (!(t <= static_cast<double>(kFloatMax))) return kFloatInf;
  if (t < -static_cast<double>(kFloatMax)) return -kFloatInf;
  float f = static_cast<float>(t);
  if (static_cast<double>(f) < t) f = NextUp(f);
  return f;
}

// Largest float f with f <= t.
float FloatAtMost(double t) {
  if (!(t >= -static_cast<double>(kFloatMax))) return -kFloatInf;
  if (t > static_cast<double>(kFloatMax)) return kFloatInf;
  float f = static_cast<float>(t);
  if (static_cast<double>(f) > t) f = NextDown(f);
  return f;
}

// Integer disparity bounds [lo, hi] within 1..255; empty as lo = 1, hi = 0.
struct ByteInterval {
  int lo = 1;
  int hi = 0;
};

ByteInterval ToByteInterval(const DisparityInterval& i) {
  ByteInterval b;
  if (i.empty()) return b;
  const double lo = std::max(i.lo, 1.0);
  const double hi = std::min(i.hi, 255.0);
  if (!(lo <= hi)) return b;  // also NaN
  // Both lie in [1, 255] now: truncation is floor.
  int c = static_cast<int>(lo);
  c += static_cast<double>(c) < lo ? 1 : 0;
  const int f = static_cast<int>(hi);
  if (c > f) return b;
  b.lo = c;
  b.hi = f;
  return b;
}

// Sum of n 16-bit column counts, in a loop the compiler vectorises (the
// pointer and count are plain locals, so nothing aliases them).
std::uint32_t SumColumns(const std::uint16_t* __restrict columns, int n) {
  std::uint32_t sum = 0;
  for (int u = 0; u < n; ++u) sum += columns[u];
  return sum;
}

// The row kernels' scatter for the frame's type.
void Scatter(const internal::RowKernels& k, const std::uint8_t* slot, const float* row, int from,
             int bands, const int* band_begin, std::uint8_t reject, const CellSums& cells) {
  k.scatter_f32(slot, row, from, bands, band_begin, reject, cells);
}
void Scatter(const internal::RowKernels& k, const std::uint8_t* slot, const std::uint8_t* row,
             int from, int bands, const int* band_begin, std::uint8_t reject,
             const CellSums& cells) {
  k.scatter_u8(slot, row, from, bands, band_begin, reject, cells);
}

}  // namespace

XhStage::XhStage(Kernels kernels) : row_kernels_(&internal::KernelTable(kernels)) {}

Kernels XhStage::kernels() const { return row_kernels_->kernels; }

void XhStage::Prepare(const XhMapLayout& layout, int rows, int levels) {
  const int width = layout.image_width();
  if (width != width_ || levels != levels_ || layout.bands() != bands_) {
    width_ = width;
    levels_ = levels;
    bands_ = layout.bands();
    slot_.assign(static_cast<std::size_t>(width), 0);
    floor_column_.assign(static_cast<std::size_t>(width), 0);
    bin_of_level_.assign(static_cast<std::size_t>(levels), 0);
    compensated_row_.assign(static_cast<std::size_t>(width) + RowSampler::kPad, 0.0f);
    segment_steps_.assign(2 * (static_cast<std::size_t>(width) + 8), 0);
    zero_row_.assign(static_cast<std::size_t>(width) + RowSampler::kPad, 0.0f);
    last_row_.assign(static_cast<std::size_t>(width) + RowSampler::kPad, 0.0f);
    const std::size_t cells = static_cast<std::size_t>(bands_) * std::max(levels, 1);
    cell_count_.assign(cells, 0);
    cell_offset_.assign(cells, 0);
    cell_disparity_.assign(cells, 0.0);
    lane_count_.assign(32 * cells, 0);
    // Bands depend on the width and their number only.
    band_begin_.assign(static_cast<std::size_t>(bands_) + 1, 0);
    for (int b = 0; b <= bands_; ++b) band_begin_[b] = layout.BandBegin(b);
    whole_chunks_ = true;
    for (int b = 0; b < bands_; ++b) whole_chunks_ = whole_chunks_ && band_begin_[b] % 32 == 0;
    const std::size_t chunks = static_cast<std::size_t>(width) / 32 + 1;
    floor_chunk_.assign(chunks, 0);
    chunk_band_.assign(chunks, 0);
    chunk_offset_.assign(chunks, 0);
    kept_chunks_.assign(chunks, internal::KeptChunk{});
    if (whole_chunks_) {
      for (std::size_t c = 0; c + 1 < chunks; ++c) {
        const int band = layout.BandOf(static_cast<int>(32 * c));
        chunk_band_[c] = static_cast<std::uint8_t>(band);
        chunk_offset_[c] = static_cast<std::uint16_t>(32 * c - band_begin_[band]);
      }
    }
  }
  if (static_cast<int>(floor_bin_of_row_.size()) < rows) floor_bin_of_row_.resize(rows);
  // Enough for any roll with the principal point inside the frame.
  const std::size_t table = 3 * static_cast<std::size_t>(rows) + 2 * width + 16;
  if (row_table_.size() < table) row_table_.resize(table);
}

void XhStage::Run(const cv::Mat& disparity, const XhStageParams& params, XhMap& map,
                  XhStageStats& stats) {
  const int type = disparity.type();
  if (type != CV_32FC1 && type != CV_8UC1) {
    throw std::invalid_argument("XhStage: disparity must be CV_32FC1 or CV_8UC1");
  }
  if (disparity.cols != params.layout.image_width()) {
    throw std::invalid_argument("XhStage: image width " + std::to_string(disparity.cols) +
                                " does not match the layout's " +
                                std::to_string(params.layout.image_width()));
  }
  if (disparity.rows > kMaxRows || disparity.cols > kMaxColumns || params.layout.bands() > 255) {
    throw std::invalid_argument("XhStage: image too large or more than 255 bands");
  }
  if (params.rotate && !(std::abs(params.rotation.angle_rad) < kHalfPi)) {
    throw std::invalid_argument("XhStage: roll compensation must be below 90 degrees");
  }
  if (params.floor_enabled) CheckFloorRows(params.floor_rows, disparity.rows);
  map.Reset(params.layout);
  stats = XhStageStats{};
  stats.first_row = std::clamp(params.first_row, 0, disparity.rows);

  const XhMapLayout& l = params.layout;
  if (type == CV_32FC1) {
    level_offset_ = 0;
    Prepare(l, disparity.rows, l.bins());
    for (int i = 0; i < levels_; ++i) bin_of_level_[i] = i;
  } else {
    // 8-bit input: one level per integer disparity in the range.
    const int lo = std::max(1, static_cast<int>(std::ceil(static_cast<double>(l.RangeLow()))));
    const int hi =
        std::min(255, static_cast<int>(std::ceil(static_cast<double>(l.RangeHigh()))) - 1);
    const int levels = std::max(0, hi - lo + 1);
    level_offset_ = levels > 0 ? lo : 1;
    Prepare(l, disparity.rows, levels);
    for (int i = 0; i < levels_; ++i) {
      bin_of_level_[i] = l.BinOf(static_cast<float>(level_offset_ + i));
    }
  }
  for (int v = 0; v < disparity.rows; ++v) {
    floor_bin_of_row_[v] =
        params.floor_enabled
            ? l.BinOf(static_cast<float>(FloorLineOfRow(params.floor, params.floor_rows, v)))
            : -1;
  }

  internal::RowCounts counts;
  const bool rotate = params.rotate && !IsIdentity(params.rotation, disparity.cols, disparity.rows);
  if (type == CV_32FC1) {
    RunRows<float>(disparity, params, rotate, map, stats, counts);
  } else {
    RunRows<std::uint8_t>(disparity, params, rotate, map, stats, counts);
  }
  Reduce(type == CV_8UC1, map);
  stats.valid_pixels = counts.valid;
  stats.accepted_pixels = static_cast<std::int64_t>(map.TotalCount());
  stats.band_pixels = counts.in_range - stats.accepted_pixels;
  stats.out_of_range_pixels = counts.valid - stats.floor_pixels - counts.in_range;
}

template <typename T>
void XhStage::RunRows(const cv::Mat& disparity, const XhStageParams& params, bool rotate,
                      XhMap& map, XhStageStats& stats, RowCounts& counts) {
  constexpr bool kFloat = std::is_same_v<T, float>;
  const XhMapLayout& l = params.layout;
  const int width = disparity.cols;
  std::optional<RowSampler> sampler;
  if (rotate) {
    const RowSampler::Margins m = RowSampler::TableMargins(params.rotation, width, disparity.rows);
    const std::size_t table = static_cast<std::size_t>(disparity.rows) + m.before + m.after;
    // Only a principal point far outside the frame needs more than Prepare made.
    if (row_table_.size() < table) row_table_.resize(table);
    sampler.emplace(params.rotation, disparity, m, *row_kernels_,
                    RowSampler::Buffers{segment_steps_.data(), row_table_.data(), zero_row_.data(),
                                        last_row_.data()});
  }
  T* compensated = reinterpret_cast<T*>(compensated_row_.data());
  const float below_range_hi = NextDown(l.RangeHigh());  // kept d < range high
  const std::uint8_t reject = static_cast<std::uint8_t>(levels_);
  const CellSums cells{cell_count_.data(), cell_offset_.data(), cell_disparity_.data(), levels_,
                       lane_count_.data()};

  // Floor pixels are summed per column while consecutive rows share the
  // floor line's bin, then handed to the bands.
  int group_bin = -2;
  // Floor pixels of chunks (ChunkWork) or of columns, summed per band.
  const ChunkWork chunk_work{floor_chunk_.data(), chunk_band_.data(), chunk_offset_.data(),
                             kept_chunks_.data(), &cells};
  const ChunkWork* const chunks = whole_chunks_ ? &chunk_work : nullptr;
  auto flush_floor = [&](int bin) {
    const std::uint16_t* columns = floor_column_.data();
    for (int band = 0; band < l.bands(); ++band) {
      const int u0 = band_begin_[band];
      const int u1 = band_begin_[band + 1];
      std::uint32_t sum = SumColumns(columns + u0, u1 - u0);
      for (int c = u0 / 32; c < u1 / 32; ++c) sum += floor_chunk_[c];
      stats.floor_pixels += sum;
      if (bin >= 0) map.floor_counts[l.Index(band, bin)] += sum;
    }
    std::memset(floor_column_.data(), 0, floor_column_.size() * sizeof(std::uint16_t));
    std::memset(floor_chunk_.data(), 0, floor_chunk_.size() * sizeof(std::uint32_t));
  };

  for (int v = stats.first_row; v < disparity.rows; ++v) {
    const int bin = floor_bin_of_row_[v];
    if (bin != group_bin) {
      if (group_bin != -2) flush_floor(group_bin);
      group_bin = bin;
    }
    const DisparityInterval floor = params.floor_enabled
                                        ? FloorIntervalOfRow(params.floor, params.floor_rows, v)
                                        : DisparityInterval::Empty();
    const DisparityInterval keep = MetricBandInterval(params.metric, v);
    const T* row = disparity.ptr<T>(v);
    int from = 0;  // kept pixels of columns from here on still to be added
    if (rotate) {
      sampler->Sample(v, compensated);
      row = compensated;
    }
    if constexpr (kFloat) {
      UprightRowF32 p;
      p.floor_lo = FloatAtLeast(floor.lo);
      p.floor_hi = FloatAtMost(floor.hi);
      p.range_lo = l.RangeLow();
      p.range_hi = l.RangeHigh();
      p.keep_lo = std::max(FloatAtLeast(keep.lo), p.range_lo);
      p.keep_hi = std::min(FloatAtMost(keep.hi), below_range_hi);
      p.inv_bin_width = l.inv_bin_width();
      p.last_bin = l.bins() - 1;
      p.reject = reject;
      p.chunks = chunks;
      from = row_kernels_->classify_f32(row, width, p, slot_.data(), floor_column_.data(), counts);
    } else {
      const ByteInterval f = ToByteInterval(floor);
      const ByteInterval range{level_offset_, level_offset_ + levels_ - 1};
      ByteInterval k = ToByteInterval(keep);
      k.lo = std::max(k.lo, range.lo);
      k.hi = std::min(k.hi, range.hi);
      if (k.lo > k.hi) k = ByteInterval{};
      UprightRowU8 p;
      p.floor_lo = static_cast<std::uint8_t>(f.lo);
      p.floor_hi = static_cast<std::uint8_t>(f.hi);
      p.keep_lo = static_cast<std::uint8_t>(k.lo);
      p.keep_hi = static_cast<std::uint8_t>(k.hi);
      p.range_lo = static_cast<std::uint8_t>(levels_ > 0 ? range.lo : 1);
      p.range_hi = static_cast<std::uint8_t>(levels_ > 0 ? range.hi : 0);
      p.reject = reject;
      p.chunks = chunks;
      from = row_kernels_->classify_u8(row, width, p, slot_.data(), floor_column_.data(), counts);
    }
    if (from < width) {
      Scatter(*row_kernels_, slot_.data(), row, from, bands_, band_begin_.data(), reject, cells);
    }
  }
  if (group_bin != -2) flush_floor(group_bin);
}

void XhStage::Reduce(bool integer_levels, XhMap& map) {
  const XhMapLayout& l = map.layout;
  if (row_kernels_->fold_lanes != nullptr) {
    row_kernels_->fold_lanes(lane_count_.data(), cell_count_.size(), cell_count_.data(),
                             cell_offset_.data());
  }
  for (int band = 0; band < bands_; ++band) {
    const double u0 = band_begin_[band];
    for (int level = 0; level < levels_; ++level) {
      const std::size_t i = static_cast<std::size_t>(band) * levels_ + level;
      const std::uint32_t count = cell_count_[i];
      if (count == 0) continue;
      const int cell = l.Index(band, bin_of_level_[level]);
      map.counts[cell] += count;
      map.column_sum[cell] += static_cast<double>(cell_offset_[i]) + count * u0;
      map.disparity_sum[cell] += integer_levels
                                     ? static_cast<double>(count) * (level_offset_ + level)
                                     : cell_disparity_[i];
      cell_count_[i] = 0;
      cell_offset_[i] = 0;
      cell_disparity_[i] = 0.0;
    }
  }
}

}  // namespace xhmap::xh
