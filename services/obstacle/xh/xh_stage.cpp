#include "services/obstacle/xh/xh_stage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// On x86-64 with GCC or Clang the upright kernels have AVX2 versions picked
// at run time; elsewhere (and on CPUs without AVX2) plain loops the
// compiler vectorises do the same work.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define XHMAP_XH_X86 1
#include <immintrin.h>
#else
#define XHMAP_XH_X86 0
#endif

// The rotated kernels are plain loops; with GCC on x86-64 Linux an AVX2
// clone is built next to the baseline one and picked at load time.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define XHMAP_XH_KERNEL __attribute__((target_clones("avx2", "default")))
#else
#define XHMAP_XH_KERNEL
#endif

namespace xhmap::xh {
namespace {

constexpr float kFloatMax = std::numeric_limits<float>::max();
constexpr float kFloatInf = std::numeric_limits<float>::infinity();
constexpr int kMaxRows = 65535;    // per-column counters are 16 bit
constexpr int kMaxColumns = 32767;  // compensated columns are stored in 16 bit
constexpr double kHalfPi = 1.57079632679489661923;

// Smallest float f with f >= t, so that for any float d: d >= t <=> d >= f.
float FloatAtLeast(double t) {
  if (!(t <= static_cast<double>(kFloatMax))) return kFloatInf;
  if (t < -static_cast<double>(kFloatMax)) return -kFloatInf;
  float f = static_cast<float>(t);
  if (static_cast<double>(f) < t) f = std::nextafter(f, kFloatInf);
  return f;
}

// Largest float f with f <= t.
float FloatAtMost(double t) {
  if (!(t >= -static_cast<double>(kFloatMax))) return -kFloatInf;
  if (t > static_cast<double>(kFloatMax)) return kFloatInf;
  float f = static_cast<float>(t);
  if (static_cast<double>(f) > t) f = std::nextafter(f, -kFloatInf);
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
  const double lo = std::ceil(std::max(i.lo, 1.0));
  const double hi = std::floor(std::min(i.hi, 255.0));
  if (lo > hi) return b;
  b.lo = static_cast<int>(lo);
  b.hi = static_cast<int>(hi);
  return b;
}

using internal::RowCounts;

struct UprightRowF32 {
  float floor_lo, floor_hi;
  float keep_lo, keep_hi;
  float range_lo, range_hi;
  float inv_bin_width;
  int last_bin;
  int reject;
};

struct UprightRowU8 {
  std::uint8_t floor_lo, floor_hi;
  std::uint8_t keep_lo, keep_hi;
  std::uint8_t range_lo, range_hi;
  std::uint8_t reject;
};

// Classification of one upright row: slot[u] is the pixel's level when it
// is kept, 'reject' otherwise; floor pixels add 1 to floor_col[u]. Plain
// loops the compiler vectorises; every other implementation must agree
// with these.
void ClassifyUprightRowF32Generic(const float* __restrict row, int u0, int n, const UprightRowF32& p,
                                  std::uint8_t* __restrict slot,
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

void ClassifyUprightRowU8Generic(const std::uint8_t* __restrict row, int u0, int n,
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

#if XHMAP_XH_X86
// AVX2 versions of the two kernels above, 32 pixels per step; the rest of
// the row goes to the generic kernel.
__attribute__((target("avx2"))) void ClassifyUprightRowF32Avx2(
    const float* __restrict row, int n, const UprightRowF32& p, std::uint8_t* __restrict slot,
    std::uint16_t* __restrict floor_col, RowCounts& counts) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 fmax = _mm256_set1_ps(kFloatMax);
  const __m256 flo = _mm256_set1_ps(p.floor_lo), fhi = _mm256_set1_ps(p.floor_hi);
  const __m256 klo = _mm256_set1_ps(p.keep_lo), khi = _mm256_set1_ps(p.keep_hi);
  const __m256 rlo = _mm256_set1_ps(p.range_lo), rhi = _mm256_set1_ps(p.range_hi);
  const __m256 inv_w = _mm256_set1_ps(p.inv_bin_width);
  const __m256i last = _mm256_set1_epi32(p.last_bin);
  const __m256i reject = _mm256_set1_epi32(p.reject);
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  __m256i valid_acc = _mm256_setzero_si256();
  __m256i in_range_acc = _mm256_setzero_si256();
  int u = 0;
  for (; u + 32 <= n; u += 32) {
    __m256i s[4];
    __m256i f[4];
    for (int j = 0; j < 4; ++j) {
      const __m256 d = _mm256_loadu_ps(row + u + 8 * j);
      const __m256 valid =
          _mm256_and_ps(_mm256_cmp_ps(d, zero, _CMP_GT_OQ), _mm256_cmp_ps(d, fmax, _CMP_LE_OQ));
      const __m256 floor = _mm256_and_ps(
          valid, _mm256_and_ps(_mm256_cmp_ps(d, flo, _CMP_GE_OQ), _mm256_cmp_ps(d, fhi, _CMP_LE_OQ)));
      const __m256 in_range = _mm256_andnot_ps(
          floor, _mm256_and_ps(_mm256_cmp_ps(d, rlo, _CMP_GE_OQ), _mm256_cmp_ps(d, rhi, _CMP_LT_OQ)));
      const __m256 keep = _mm256_andnot_ps(
          floor, _mm256_and_ps(_mm256_cmp_ps(d, klo, _CMP_GE_OQ), _mm256_cmp_ps(d, khi, _CMP_LE_OQ)));
      valid_acc = _mm256_sub_epi32(valid_acc, _mm256_castps_si256(valid));
      in_range_acc = _mm256_sub_epi32(in_range_acc, _mm256_castps_si256(in_range));
      const __m256 x = _mm256_blendv_ps(rlo, d, keep);
      __m256i bin = _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_sub_ps(x, rlo), inv_w));
      bin = _mm256_min_epi32(bin, last);
      s[j] = _mm256_blendv_epi8(reject, bin, _mm256_castps_si256(keep));
      f[j] = _mm256_castps_si256(floor);
    }
    // 4 x 8 int32 -> 32 bytes; packs work per 128-bit lane, so reorder.
    const __m256i s01 = _mm256_packs_epi32(s[0], s[1]);
    const __m256i s23 = _mm256_packs_epi32(s[2], s[3]);
    const __m256i bytes = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(s01, s23), order);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(slot + u), bytes);
    // Floor masks (-1) as 16-bit lanes, subtracted from the column counts.
    const __m256i f01 = _mm256_permute4x64_epi64(_mm256_packs_epi32(f[0], f[1]), 0xd8);
    const __m256i f23 = _mm256_permute4x64_epi64(_mm256_packs_epi32(f[2], f[3]), 0xd8);
    __m256i* c0 = reinterpret_cast<__m256i*>(floor_col + u);
    __m256i* c1 = reinterpret_cast<__m256i*>(floor_col + u + 16);
    _mm256_storeu_si256(c0, _mm256_sub_epi16(_mm256_loadu_si256(c0), f01));
    _mm256_storeu_si256(c1, _mm256_sub_epi16(_mm256_loadu_si256(c1), f23));
  }
  alignas(32) std::int32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), valid_acc);
  for (int k = 0; k < 8; ++k) counts.valid += lanes[k];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), in_range_acc);
  for (int k = 0; k < 8; ++k) counts.in_range += lanes[k];
  ClassifyUprightRowF32Generic(row, u, n, p, slot, floor_col, counts);
}

// Bytes of x within [lo, hi], unsigned: x >= lo <=> max(x, lo) == x.
__attribute__((target("avx2"), always_inline)) inline __m256i InsideU8(__m256i x, __m256i lo,
                                                                        __m256i hi) {
  return _mm256_and_si256(_mm256_cmpeq_epi8(_mm256_max_epu8(x, lo), x),
                          _mm256_cmpeq_epi8(_mm256_min_epu8(x, hi), x));
}

__attribute__((target("avx2"))) void ClassifyUprightRowU8Avx2(
    const std::uint8_t* __restrict row, int n, const UprightRowU8& p,
    std::uint8_t* __restrict slot, std::uint16_t* __restrict floor_col, RowCounts& counts) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i ones = _mm256_set1_epi8(1);
  const __m256i flo = _mm256_set1_epi8(static_cast<char>(p.floor_lo));
  const __m256i fhi = _mm256_set1_epi8(static_cast<char>(p.floor_hi));
  const __m256i klo = _mm256_set1_epi8(static_cast<char>(p.keep_lo));
  const __m256i khi = _mm256_set1_epi8(static_cast<char>(p.keep_hi));
  const __m256i rlo = _mm256_set1_epi8(static_cast<char>(p.range_lo));
  const __m256i rhi = _mm256_set1_epi8(static_cast<char>(p.range_hi));
  const __m256i reject = _mm256_set1_epi8(static_cast<char>(p.reject));
  __m256i valid_acc = zero;
  __m256i in_range_acc = zero;
  int u = 0;
  for (; u + 32 <= n; u += 32) {
    const __m256i d = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + u));
    const __m256i floor = InsideU8(d, flo, fhi);
    const __m256i in_range = _mm256_andnot_si256(floor, InsideU8(d, rlo, rhi));
    const __m256i keep = _mm256_andnot_si256(floor, InsideU8(d, klo, khi));
    const __m256i s = _mm256_blendv_epi8(reject, _mm256_sub_epi8(d, rlo), keep);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(slot + u), s);
    const __m256i valid = _mm256_andnot_si256(_mm256_cmpeq_epi8(d, zero), ones);
    valid_acc = _mm256_add_epi64(valid_acc, _mm256_sad_epu8(valid, zero));
    in_range_acc =
        _mm256_add_epi64(in_range_acc, _mm256_sad_epu8(_mm256_and_si256(in_range, ones), zero));
    const __m256i f0 = _mm256_cvtepi8_epi16(_mm256_castsi256_si128(floor));
    const __m256i f1 = _mm256_cvtepi8_epi16(_mm256_extracti128_si256(floor, 1));
    __m256i* c0 = reinterpret_cast<__m256i*>(floor_col + u);
    __m256i* c1 = reinterpret_cast<__m256i*>(floor_col + u + 16);
    _mm256_storeu_si256(c0, _mm256_sub_epi16(_mm256_loadu_si256(c0), f0));
    _mm256_storeu_si256(c1, _mm256_sub_epi16(_mm256_loadu_si256(c1), f1));
  }
  alignas(32) std::int64_t lanes[4];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), valid_acc);
  for (int k = 0; k < 4; ++k) counts.valid += lanes[k];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), in_range_acc);
  for (int k = 0; k < 4; ++k) counts.in_range += lanes[k];
  ClassifyUprightRowU8Generic(row, u, n, p, slot, floor_col, counts);
}

bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have;
}
#endif

void ClassifyUprightRow(const float* row, int n, const UprightRowF32& p, std::uint8_t* slot,
                        std::uint16_t* floor_col, RowCounts& counts) {
#if XHMAP_XH_X86
  if (HaveAvx2()) return ClassifyUprightRowF32Avx2(row, n, p, slot, floor_col, counts);
#endif
  ClassifyUprightRowF32Generic(row, 0, n, p, slot, floor_col, counts);
}

void ClassifyUprightRow(const std::uint8_t* row, int n, const UprightRowU8& p, std::uint8_t* slot,
                        std::uint16_t* floor_col, RowCounts& counts) {
#if XHMAP_XH_X86
  if (HaveAvx2()) return ClassifyUprightRowU8Avx2(row, n, p, slot, floor_col, counts);
#endif
  ClassifyUprightRowU8Generic(row, 0, n, p, slot, floor_col, counts);
}

// One source row under rotation: pixel u lands at column floor(tu) and row
// floor(tv) of the compensated frame, tu = au + c u, tv = av + s u (the
// half pixel of rounding is folded into au and av).
struct RotatedRow {
  float au, av, c, s;
  float width, first_row, rows;
  float floor_k, increment, spread;  // floor when |r - floor_k - increment d| <= spread
  float s0, s1, a, b;                // kept when a d <= s0 + s1 r <= b d
  float range_lo, range_hi, inv_bin_width;
  int last_bin;
  int reject;
};

template <typename T>
inline void ClassifyRotated(const T* __restrict row, int u0, int u1, const RotatedRow& p,
                            std::uint8_t* __restrict slot, std::int16_t* __restrict dest,
                            std::uint8_t* __restrict floor_mask, RowCounts& counts) {
  const float au = p.au, av = p.av, c = p.c, s = p.s;
  const float width = p.width, first = p.first_row, rows = p.rows;
  const float fk = p.floor_k, inc = p.increment, spread = p.spread;
  const float s0 = p.s0, s1 = p.s1, a = p.a, b = p.b;
  const float rlo = p.range_lo, rhi = p.range_hi, inv_w = p.inv_bin_width;
  const int last = p.last_bin;
  const int reject = p.reject;
  int valid_count = 0;
  int in_range_count = 0;
  for (int u = u0; u < u1; ++u) {
    const float fu = static_cast<float>(u);
    const float tu = au + c * fu;
    const float tv = av + s * fu;
    const int inside = int(tu >= 0.0f) & int(tu < width) & int(tv >= first) & int(tv < rows);
    const int q = static_cast<int>(tu);
    const float r = static_cast<float>(static_cast<int>(tv));
    const float d = static_cast<float>(row[u]);
    const int valid = inside & int(d > 0.0f) & int(d <= kFloatMax);
    const float e = r - fk - inc * d;
    const int floor = valid & int(e >= -spread) & int(e <= spread);
    const float sv = s0 + s1 * r;
    const int in_band = int(a * d <= sv) & int(sv <= b * d);
    const int in_range = inside & int(d >= rlo) & int(d < rhi) & (floor ^ 1);
    const int keep = in_range & in_band;
    float x = d > rlo ? d : rlo;
    x = x < rhi ? x : rlo;
    int bin = static_cast<int>((x - rlo) * inv_w);
    bin = bin < last ? bin : last;
    slot[u] = static_cast<std::uint8_t>((bin & -keep) | (reject & (keep - 1)));
    dest[u] = static_cast<std::int16_t>(q);
    floor_mask[u] = static_cast<std::uint8_t>(floor);
    valid_count += valid;
    in_range_count += in_range;
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
}

XHMAP_XH_KERNEL void ClassifyRotatedRowF32(const float* __restrict row, int u0, int u1,
                                           RotatedRow p, std::uint8_t* __restrict slot,
                                           std::int16_t* __restrict dest,
                                           std::uint8_t* __restrict floor_mask,
                                           RowCounts& counts) {
  ClassifyRotated(row, u0, u1, p, slot, dest, floor_mask, counts);
}

XHMAP_XH_KERNEL void ClassifyRotatedRowU8(const std::uint8_t* __restrict row, int u0, int u1,
                                          RotatedRow p, std::uint8_t* __restrict slot,
                                          std::int16_t* __restrict dest,
                                          std::uint8_t* __restrict floor_mask,
                                          RowCounts& counts) {
  ClassifyRotated(row, u0, u1, p, slot, dest, floor_mask, counts);
}

// Per (band, level) sums of the kept pixels: count, sum of (u - band
// begin), sum of d. Layout [band * levels + level].
struct CellSums {
  std::uint32_t* count;
  std::uint64_t* offset;
  double* disparity;
  int levels;
};

inline void AddPixel(const CellSums& c, int band, int level, int offset, double d) {
  const std::size_t i = static_cast<std::size_t>(band) * c.levels + level;
  ++c.count[i];
  c.offset[i] += static_cast<std::uint64_t>(offset);
  c.disparity[i] += d;
}

// Adds the kept pixels of one upright row, band by band. With SSE2, every
// 16 pixels are taken one distinct slot value at a time: a compare gives
// the pixels of that value, byte sums give their number and column offsets
// (obstacle surfaces give runs of equal slots; 16 rejected pixels cost one
// comparison).
template <typename T>
void ScatterUpright(const std::uint8_t* slot, const T* row, int bands, const int* band_begin,
                    std::uint8_t reject, const CellSums& cells) {
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    int u = u0;
#if defined(__SSE2__)
    const __m128i rejected = _mm_set1_epi8(static_cast<char>(reject));
    const __m128i zero = _mm_setzero_si128();
    const __m128i ones = _mm_set1_epi8(1);
    const __m128i lane = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
    // Adds the pixels of this chunk selected by 'eq' to level s.
    auto add = [&](std::uint8_t s, __m128i eq) {
      const __m128i n2 = _mm_sad_epu8(_mm_and_si128(eq, ones), zero);
      const __m128i k2 = _mm_sad_epu8(_mm_and_si128(eq, lane), zero);
      const int n = _mm_cvtsi128_si32(n2) + _mm_extract_epi16(n2, 4);
      const int k = _mm_cvtsi128_si32(k2) + _mm_extract_epi16(k2, 4);
      const std::size_t i = static_cast<std::size_t>(band) * cells.levels + s;
      cells.count[i] += static_cast<std::uint32_t>(n);
      cells.offset[i] += static_cast<std::uint64_t>(k + n * (u - u0));
      if constexpr (std::is_same_v<T, float>) {
        const __m128i lo = _mm_unpacklo_epi8(eq, eq);
        const __m128i hi = _mm_unpackhi_epi8(eq, eq);
        __m128 sum =
            _mm_and_ps(_mm_loadu_ps(row + u), _mm_castsi128_ps(_mm_unpacklo_epi16(lo, lo)));
        sum = _mm_add_ps(sum, _mm_and_ps(_mm_loadu_ps(row + u + 4),
                                         _mm_castsi128_ps(_mm_unpackhi_epi16(lo, lo))));
        sum = _mm_add_ps(sum, _mm_and_ps(_mm_loadu_ps(row + u + 8),
                                         _mm_castsi128_ps(_mm_unpacklo_epi16(hi, hi))));
        sum = _mm_add_ps(sum, _mm_and_ps(_mm_loadu_ps(row + u + 12),
                                         _mm_castsi128_ps(_mm_unpackhi_epi16(hi, hi))));
        sum = _mm_add_ps(sum, _mm_movehl_ps(sum, sum));
        sum = _mm_add_ss(sum, _mm_shuffle_ps(sum, sum, 1));
        cells.disparity[i] += _mm_cvtss_f32(sum);
      }  // 8-bit levels are integer disparities: Reduce knows their sum.
    };
    for (; u + 16 <= u1; u += 16) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(slot + u));
      unsigned left =
          ~static_cast<unsigned>(_mm_movemask_epi8(_mm_cmpeq_epi8(v, rejected))) & 0xffffu;
      while (left != 0) {
        const std::uint8_t s = slot[u + __builtin_ctz(left)];
        const __m128i eq = _mm_cmpeq_epi8(v, _mm_set1_epi8(static_cast<char>(s)));
        left &= ~static_cast<unsigned>(_mm_movemask_epi8(eq));
        add(s, eq);
      }
    }
#endif
    for (; u < u1; ++u) {
      const std::uint8_t s = slot[u];
      if (s != reject) AddPixel(cells, band, s, u - u0, static_cast<double>(row[u]));
    }
  }
}

// As ScatterUpright for a rotated row: pixel u goes to column dest[u].
// Consecutive kept pixels mostly fall in one cell, so sums are kept in
// registers while the cell stays the same (disparities in fixed point,
// which keeps the running sum off the floating-point latency chain).
template <typename T>
void ScatterRotated(const std::uint8_t* slot, const std::int16_t* dest, const T* row, int u0,
                    int u1, const std::uint8_t* band_of_column, const int* band_begin,
                    std::uint8_t reject, const CellSums& cells) {
  constexpr double kFixed = 65536.0;  // disparity fixed point [1/px]
  std::size_t cell = 0;
  std::uint32_t n = 0;
  std::uint64_t offset = 0;
  std::int64_t fixed = 0;
  auto flush = [&]() {
    if (n == 0) return;
    cells.count[cell] += n;
    cells.offset[cell] += offset;
    cells.disparity[cell] += static_cast<double>(fixed) / kFixed;
  };
  const std::uint64_t reject_word = 0x0101010101010101ull * reject;
  for (int u = u0; u < u1; ++u) {
    if ((u & 7) == 0 && u + 8 <= u1) {
      std::uint64_t word;
      std::memcpy(&word, slot + u, sizeof(word));
      if (word == reject_word) {
        u += 7;
        continue;
      }
    }
    const std::uint8_t s = slot[u];
    if (s == reject) continue;
    const int q = dest[u];
    const int band = band_of_column[q];
    const std::size_t i = static_cast<std::size_t>(band) * cells.levels + s;
    if (i != cell || n == 0) {
      flush();
      cell = i;
      n = 0;
      offset = 0;
      fixed = 0;
    }
    ++n;
    offset += static_cast<std::uint64_t>(q - band_begin[band]);
    fixed += static_cast<std::int64_t>(static_cast<double>(row[u]) * kFixed);
  }
  flush();
}

// ceil for values well inside the int range (no library call).
int CeilToInt(double x) {
  const int i = static_cast<int>(x);
  return i + (static_cast<double>(i) < x ? 1 : 0);
}

unsigned SumBytes(const std::uint8_t* p, int n) {
  unsigned s = 0;
  for (int i = 0; i < n; ++i) s += p[i];
  return s;
}

// u range (clamped to [0, width)) where lo <= p + q u < hi, with one pixel
// of margin; the kernels test every pixel exactly.
void SolveRange(double p, double q, double lo, double hi, int width, int& u0, int& u1) {
  double a = 0.0;
  double b = width;
  if (q > 0.0) {
    a = (lo - p) / q;
    b = (hi - p) / q;
  } else if (q < 0.0) {
    a = (hi - p) / q;
    b = (lo - p) / q;
  } else if (!(p >= lo && p < hi)) {
    u0 = u1 = 0;
    return;
  }
  u0 = std::max(u0, static_cast<int>(std::floor(std::max(a, -1.0))) - 1);
  u1 = std::min(u1, static_cast<int>(std::ceil(std::min(b, width + 1.0))) + 1);
}

}  // namespace

void XhStage::Prepare(const XhMapLayout& layout, int rows, int levels) {
  const int width = layout.image_width();
  if (width != width_ || levels != levels_ || layout.bands() != bands_) {
    width_ = width;
    levels_ = levels;
    bands_ = layout.bands();
    slot_.assign(static_cast<std::size_t>(width), 0);
    floor_mask_.assign(static_cast<std::size_t>(width), 0);
    dest_column_.assign(static_cast<std::size_t>(width), 0);
    floor_column_.assign(static_cast<std::size_t>(width), 0);
    bin_of_level_.assign(static_cast<std::size_t>(levels), 0);
    const std::size_t cells = static_cast<std::size_t>(bands_) * std::max(levels, 1);
    cell_count_.assign(cells, 0);
    cell_offset_.assign(cells, 0);
    cell_disparity_.assign(cells, 0.0);
    band_of_column_.assign(static_cast<std::size_t>(width), 0);
    band_begin_.assign(static_cast<std::size_t>(bands_) + 1, 0);
  }
  for (int u = 0; u < width; ++u) band_of_column_[u] = static_cast<std::uint8_t>(layout.BandOf(u));
  for (int b = 0; b <= bands_; ++b) band_begin_[b] = layout.BandBegin(b);
  if (static_cast<int>(floor_bin_of_row_.size()) < rows) floor_bin_of_row_.resize(rows);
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
        params.floor_enabled ? l.BinOf(static_cast<float>(FloorDisparityAtRow(params.floor, v)))
                             : -1;
  }

  internal::RowCounts counts;
  const bool rotate = params.rotate && !IsIdentity(params.rotation, disparity.cols, disparity.rows);
  if (type == CV_32FC1) {
    rotate ? RunRotated<float>(disparity, params, map, stats, counts)
           : RunUpright<float>(disparity, params, map, stats, counts);
  } else {
    rotate ? RunRotated<std::uint8_t>(disparity, params, map, stats, counts)
           : RunUpright<std::uint8_t>(disparity, params, map, stats, counts);
  }
  Reduce(type == CV_8UC1, map);
  stats.valid_pixels = counts.valid;
  stats.accepted_pixels = static_cast<std::int64_t>(map.TotalCount());
  stats.band_pixels = counts.in_range - stats.accepted_pixels;
  stats.out_of_range_pixels = counts.valid - stats.floor_pixels - counts.in_range;
}

template <typename T>
void XhStage::RunUpright(const cv::Mat& disparity, const XhStageParams& params, XhMap& map,
                         XhStageStats& stats, RowCounts& counts) {
  constexpr bool kFloat = std::is_same_v<T, float>;
  const XhMapLayout& l = params.layout;
  const int width = disparity.cols;
  const std::uint8_t reject = static_cast<std::uint8_t>(levels_);
  const CellSums cells{cell_count_.data(), cell_offset_.data(), cell_disparity_.data(), levels_};

  // Floor pixels are summed per column while consecutive rows share the
  // floor line's bin, then handed to the bands.
  int group_bin = -2;
  auto flush_floor = [&](int bin) {
    for (int band = 0; band < l.bands(); ++band) {
      std::uint32_t sum = 0;
      for (int u = band_begin_[band]; u < band_begin_[band + 1]; ++u) sum += floor_column_[u];
      stats.floor_pixels += sum;
      if (bin >= 0) map.floor_counts[l.Index(band, bin)] += sum;
    }
    std::fill(floor_column_.begin(), floor_column_.end(), std::uint16_t{0});
  };

  for (int v = stats.first_row; v < disparity.rows; ++v) {
    const int bin = floor_bin_of_row_[v];
    if (bin != group_bin) {
      if (group_bin != -2) flush_floor(group_bin);
      group_bin = bin;
    }
    const DisparityInterval floor = params.floor_enabled
                                        ? FloorDisparityInterval(params.floor, v)
                                        : DisparityInterval::Empty();
    const DisparityInterval keep = MetricBandInterval(params.metric, v);
    const T* row = disparity.ptr<T>(v);
    if constexpr (kFloat) {
      UprightRowF32 p;
      p.floor_lo = FloatAtLeast(floor.lo);
      p.floor_hi = FloatAtMost(floor.hi);
      p.range_lo = l.RangeLow();
      p.range_hi = l.RangeHigh();
      p.keep_lo = std::max(FloatAtLeast(keep.lo), p.range_lo);
      p.keep_hi = std::min(FloatAtMost(keep.hi), std::nextafter(p.range_hi, -kFloatInf));
      p.inv_bin_width = l.inv_bin_width();
      p.last_bin = l.bins() - 1;
      p.reject = reject;
      ClassifyUprightRow(row, width, p, slot_.data(), floor_column_.data(), counts);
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
      ClassifyUprightRow(row, width, p, slot_.data(), floor_column_.data(), counts);
    }
    ScatterUpright(slot_.data(), row, bands_, band_begin_.data(), reject, cells);
  }
  if (group_bin != -2) flush_floor(group_bin);
}

template <typename T>
void XhStage::RunRotated(const cv::Mat& disparity, const XhStageParams& params, XhMap& map,
                         XhStageStats& stats, RowCounts& counts) {
  constexpr bool kFloat = std::is_same_v<T, float>;
  const XhMapLayout& l = params.layout;
  const ImageRotation& r = params.rotation;
  const int width = disparity.cols;
  const int rows = disparity.rows;
  const std::uint8_t reject = static_cast<std::uint8_t>(levels_);
  const CellSums cells{cell_count_.data(), cell_offset_.data(), cell_disparity_.data(), levels_};

  RotatedRow p;
  p.c = static_cast<float>(r.cos_a);
  p.s = static_cast<float>(r.sin_a);
  p.width = static_cast<float>(width);
  p.first_row = static_cast<float>(stats.first_row);
  p.rows = static_cast<float>(rows);
  if (params.floor_enabled) {
    p.floor_k = static_cast<float>(params.floor.base_row_px - params.floor.increment_rows_per_px *
                                                                   params.floor.reference_disparity_px);
    p.increment = static_cast<float>(params.floor.increment_rows_per_px);
    p.spread = static_cast<float>(params.floor.spread_rows);
  } else {
    p.floor_k = 0.0f;
    p.increment = 0.0f;
    p.spread = -1.0f;  // never floor
  }
  if (params.metric.enabled) {
    p.s0 = static_cast<float>(params.metric.s0);
    p.s1 = static_cast<float>(params.metric.s1);
    p.a = static_cast<float>(params.metric.a);
    p.b = static_cast<float>(params.metric.b);
  } else {
    p.s0 = p.s1 = 0.0f;
    p.a = -kFloatInf;
    p.b = kFloatInf;
  }
  if constexpr (kFloat) {
    p.range_lo = l.RangeLow();
    p.range_hi = l.RangeHigh();
    p.inv_bin_width = l.inv_bin_width();
    p.last_bin = l.bins() - 1;
  } else {
    // Levels are integer disparities; level = d - offset.
    p.range_lo = static_cast<float>(level_offset_);
    p.range_hi = static_cast<float>(level_offset_ + levels_);
    p.inv_bin_width = 1.0f;
    p.last_bin = std::max(0, levels_ - 1);
  }
  p.reject = reject;
  const double inv_cos = 1.0 / r.cos_a;

  for (int v = 0; v < rows; ++v) {
    // tu = u' + 1/2 and tv = v' + 1/2, linear along the source row.
    const double au = r.cx_px - r.cos_a * r.cx_px - r.sin_a * (v - r.cy_px) + 0.5;
    const double av = r.cy_px - r.sin_a * r.cx_px + r.cos_a * (v - r.cy_px) + 0.5;
    int u0 = 0;
    int u1 = width;
    SolveRange(au, r.cos_a, 0.0, width, width, u0, u1);
    SolveRange(av, r.sin_a, stats.first_row, rows, width, u0, u1);
    u0 = std::max(u0, 0);
    u1 = std::min(u1, width);
    if (u0 >= u1) continue;
    p.au = static_cast<float>(au);
    p.av = static_cast<float>(av);
    const T* row = disparity.ptr<T>(v);
    if constexpr (kFloat) {
      ClassifyRotatedRowF32(row, u0, u1, p, slot_.data(), dest_column_.data(), floor_mask_.data(),
                            counts);
    } else {
      ClassifyRotatedRowU8(row, u0, u1, p, slot_.data(), dest_column_.data(), floor_mask_.data(),
                           counts);
    }
    ScatterRotated(slot_.data(), dest_column_.data(), row, u0, u1, band_of_column_.data(),
                   band_begin_.data(), reject, cells);
    stats.floor_pixels += SumBytes(floor_mask_.data() + u0, u1 - u0);
    // Floor evidence per compensated band, at the floor bin of the
    // compensated row in the middle of the band's stretch of this row:
    // compensated column q(u) = floor(au + c u) starts band b at
    // u = ceil((begin(b) - au) / c).
    int s0 = std::max(u0, CeilToInt((band_begin_[0] - au) * inv_cos));
    for (int band = 0; band < l.bands(); ++band) {
      const int end = std::min(u1, CeilToInt((band_begin_[band + 1] - au) * inv_cos));
      if (s0 < end) {
        const unsigned n = SumBytes(floor_mask_.data() + s0, end - s0);
        const int mid_row = static_cast<int>(av + r.sin_a * 0.5 * (s0 + end - 1));
        if (n != 0 && mid_row >= stats.first_row && mid_row < rows) {
          const int bin = floor_bin_of_row_[mid_row];
          if (bin >= 0) map.floor_counts[l.Index(band, bin)] += n;
        }
      }
      s0 = std::max(s0, end);
    }
  }
}

void XhStage::Reduce(bool integer_levels, XhMap& map) {
  const XhMapLayout& l = map.layout;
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

void ReferenceXhStage::Run(const cv::Mat& disparity, const XhStageParams& params, XhMap& map,
                           XhStageStats& stats) {
  if (disparity.type() != CV_32FC1 && disparity.type() != CV_8UC1) {
    throw std::invalid_argument("ReferenceXhStage: disparity must be CV_32FC1 or CV_8UC1");
  }
  if (params.rotate) {
    CompensateRoll(disparity, params.rotation, compensated_);
  } else {
    disparity.copyTo(compensated_);
  }
  if (params.floor_enabled) {
    RemoveFloor(compensated_, params.floor, no_floor_, &floor_mask_);
  } else {
    compensated_.copyTo(no_floor_);
    floor_mask_.create(compensated_.size(), CV_8UC1);
    floor_mask_.setTo(0);
  }
  const int first_row = std::clamp(params.first_row, 0, disparity.rows);
  ApplyHeightBand(no_floor_, first_row, params.metric, kept_, &band_mask_);
  map.Reset(params.layout);
  AccumulateXhMap(kept_, first_row, map);
  if (params.floor_enabled) AccumulateFloorEvidence(floor_mask_, params.floor, first_row, map);

  stats = XhStageStats{};
  stats.first_row = first_row;
  cv::Mat as_float;
  compensated_.convertTo(as_float, CV_32F);
  for (int v = first_row; v < as_float.rows; ++v) {
    const float* d = as_float.ptr<float>(v);
    const std::uint8_t* floor = floor_mask_.ptr<std::uint8_t>(v);
    const std::uint8_t* band = band_mask_.ptr<std::uint8_t>(v);
    for (int u = 0; u < as_float.cols; ++u) {
      if (!(d[u] > 0.0f && d[u] <= kFloatMax)) continue;
      ++stats.valid_pixels;
      if (floor[u]) {
        ++stats.floor_pixels;
      } else if (params.layout.BinOf(d[u]) < 0) {
        ++stats.out_of_range_pixels;
      } else if (band[u]) {
        ++stats.band_pixels;
      } else {
        ++stats.accepted_pixels;
      }
    }
  }
}

}  // namespace xhmap::xh
