// The portable row kernels: plain loops the compiler vectorises for the
// target it builds for. They define what every other kernel set computes.

#include "services/obstacle/xh/xh_stage_internal.h"

namespace xhmap::xh::internal {

void ClassifyUprightRowF32Portable(const float* __restrict row, int u0, int n,
                                   const UprightRowF32& p, std::uint8_t* __restrict slot,
                                   std::uint16_t* __restrict floor_col, RowCounts& counts) {
  const float flo = p.floor_lo, fhi = p.floor_hi, klo = p.keep_lo, khi = p.keep_hi;
  const float rlo = p.range_lo, rhi = p.range_hi, inv_w = p.inv_bin_width;
  const int last = p.last_bin;
  const int reject = p.reject;
  int valid_count = 0;
  int in_range_count = 0;
  for (int u = u0; u < n; ++u) {
    const float d = row[u];
    // Masks are ints (0/1) and selects are bit operations so that the loop
    // vectorises. Range and keep bounds are finite and above 0, so they
    // refuse NaN and Inf.
    const int valid = int(d > 0.0f) & int(d <= kFloatMax);
    const int floor = valid & int(d >= flo) & int(d <= fhi);
    const int not_floor = floor ^ 1;
    const int in_range = int(d >= rlo) & int(d < rhi) & not_floor;
    const int keep = int(d >= klo) & int(d <= khi) & not_floor;
    float x = d > rlo ? d : rlo;
    x = x < rhi ? x : rlo;
    int bin = static_cast<int>((x - rlo) * inv_w);
    bin = bin < last ? bin : last;
    slot[u] = static_cast<std::uint8_t>((bin & -keep) | (reject & (keep - 1)));
    floor_col[u] = static_cast<std::uint16_t>(floor_col[u] + floor);
    valid_count += valid;
    in_range_count += in_range;
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
}

void ClassifyUprightRowU8Portable(const std::uint8_t* __restrict row, int u0, int n,
                                  const UprightRowU8& p, std::uint8_t* __restrict slot,
                                  std::uint16_t* __restrict floor_col, RowCounts& counts) {
  const std::uint8_t flo = p.floor_lo, fhi = p.floor_hi, klo = p.keep_lo, khi = p.keep_hi;
  const std::uint8_t rlo = p.range_lo, rhi = p.range_hi, reject = p.reject;
  int valid_count = 0;
  int in_range_count = 0;
  for (int u = u0; u < n; ++u) {
    const std::uint8_t d = row[u];
    // Bounds are >= 1, so 0 (no match) is never floor, in range or kept.
    const std::uint8_t floor = (d >= flo) & (d <= fhi);
    const std::uint8_t not_floor = floor ^ 1;
    const std::uint8_t in_range = (d >= rlo) & (d <= rhi) & not_floor;
    const std::uint8_t keep = (d >= klo) & (d <= khi) & not_floor;
    slot[u] = keep ? static_cast<std::uint8_t>(d - rlo) : reject;
    floor_col[u] = static_cast<std::uint16_t>(floor_col[u] + floor);
    valid_count += d != 0;
    in_range_count += in_range;
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
}

namespace {

void AddPixel(const CellSums& c, int band, int level, int offset, double d) {
  const std::size_t i = static_cast<std::size_t>(band) * c.levels + level;
  ++c.count[i];
  c.offset[i] += static_cast<std::uint64_t>(offset);
  c.disparity[i] += d;
}

}  // namespace

template <typename T>
void ScatterColumnsPortable(const std::uint8_t* slot, const T* row, int u, int u1, int band, int u0,
                            std::uint8_t reject, const CellSums& cells) {
  for (; u < u1; ++u) {
    const std::uint8_t s = slot[u];
    if (s != reject) AddPixel(cells, band, s, u - u0, static_cast<double>(row[u]));
  }
}

template void ScatterColumnsPortable(const std::uint8_t*, const float*, int, int, int, int,
                                     std::uint8_t, const CellSums&);
template void ScatterColumnsPortable(const std::uint8_t*, const std::uint8_t*, int, int, int, int,
                                     std::uint8_t, const CellSums&);

namespace {

int ClassifyF32(const float* row, int n, const UprightRowF32& p, std::uint8_t* slot,
                std::uint16_t* floor_col, RowCounts& counts) {
  ClassifyUprightRowF32Portable(row, 0, n, p, slot, floor_col, counts);
  return 0;
}

int ClassifyU8(const std::uint8_t* row, int n, const UprightRowU8& p, std::uint8_t* slot,
               std::uint16_t* floor_col, RowCounts& counts) {
  ClassifyUprightRowU8Portable(row, 0, n, p, slot, floor_col, counts);
  return 0;
}

bool StepPixels(const SampleLine& line, double from, double step, int width, int* out) {
  return StepPixelsPortable(line, from, step, 0, width, out);
}

}  // namespace

const RowKernels& PortableKernels() {
  static const RowKernels kernels{Kernels::kPortable,
                                  ClassifyF32,
                                  ClassifyU8,
                                  ScatterByBand<float, ScatterColumnsPortable<float>>,
                                  ScatterByBand<std::uint8_t, ScatterColumnsPortable<std::uint8_t>>,
                                  nullptr,
                                  StepPixels,
                                  false};
  return kernels;
}

}  // namespace xhmap::xh::internal
