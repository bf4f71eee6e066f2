#include "services/obstacle/xh/xh_stage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// On x86-64 with GCC or Clang the row kernels have AVX2 versions picked at
// run time; elsewhere (and on CPUs without AVX2) plain loops the compiler
// vectorises do the same work.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define XHMAP_XH_X86 1
#include <immintrin.h>
#else
#define XHMAP_XH_X86 0
#endif

namespace xhmap::xh {
namespace {

constexpr float kFloatMax = std::numeric_limits<float>::max();
constexpr float kFloatInf = std::numeric_limits<float>::infinity();
constexpr int kMaxRows = 65535;     // per-column counters are 16 bit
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
void ClassifyUprightRowF32Generic(const float* __restrict row, int u0, int n,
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
__attribute__((target("avx2"))) void ClassifyUprightRowF32Avx2(const float* __restrict row, int n,
                                                               const UprightRowF32& p,
                                                               std::uint8_t* __restrict slot,
                                                               std::uint16_t* __restrict floor_col,
                                                               RowCounts& counts) {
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
      const __m256 floor = _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(d, flo, _CMP_GE_OQ),
                                                              _mm256_cmp_ps(d, fhi, _CMP_LE_OQ)));
      const __m256 in_range = _mm256_andnot_ps(
          floor,
          _mm256_and_ps(_mm256_cmp_ps(d, rlo, _CMP_GE_OQ), _mm256_cmp_ps(d, rhi, _CMP_LT_OQ)));
      const __m256 keep = _mm256_andnot_ps(floor, _mm256_and_ps(_mm256_cmp_ps(d, klo, _CMP_GE_OQ),
                                                                _mm256_cmp_ps(d, khi, _CMP_LE_OQ)));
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

__attribute__((target("avx2"))) void ClassifyUprightRowU8Avx2(const std::uint8_t* __restrict row,
                                                              int n, const UprightRowU8& p,
                                                              std::uint8_t* __restrict slot,
                                                              std::uint16_t* __restrict floor_col,
                                                              RowCounts& counts) {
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

#endif

std::atomic<internal::Kernels> g_kernels{internal::Kernels::kBest};

#if XHMAP_XH_X86
bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have && g_kernels.load(std::memory_order_relaxed) == internal::Kernels::kBest;
}
#endif

// SSE2 is part of x86-64; the portable loops can still be chosen (tests).
bool UseSse2() { return g_kernels.load(std::memory_order_relaxed) != internal::Kernels::kPortable; }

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

#if XHMAP_XH_X86
// AVX2 version of ClassifyRotated, 16 pixels per step with the same float
// operations in the same order (so both give the same result).
template <typename T>
__attribute__((target("avx2"), always_inline)) inline __m256 LoadAsFloat(const T* p) {
  if constexpr (std::is_same_v<T, float>) {
    return _mm256_loadu_ps(p);
  } else {
    const __m128i bytes = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
    return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(bytes));
  }
}

// kInside: the caller knows every pixel lands inside the used part of the
// compensated frame, so that test is left out.
template <bool kInside, typename T>
__attribute__((target("avx2"))) void ClassifyRotatedAvx2(
    const T* __restrict row, int u0, int u1, const RotatedRow& p, std::uint8_t* __restrict slot,
    std::int16_t* __restrict dest, std::uint8_t* __restrict floor_mask, RowCounts& counts) {
  const __m256 au = _mm256_set1_ps(p.au), av = _mm256_set1_ps(p.av);
  const __m256 c = _mm256_set1_ps(p.c), s = _mm256_set1_ps(p.s);
  const __m256 zero = _mm256_setzero_ps(), fmax = _mm256_set1_ps(kFloatMax);
  const __m256 width = _mm256_set1_ps(p.width), first = _mm256_set1_ps(p.first_row);
  const __m256 rows = _mm256_set1_ps(p.rows);
  const __m256 fk = _mm256_set1_ps(p.floor_k), inc = _mm256_set1_ps(p.increment);
  const __m256 spread = _mm256_set1_ps(p.spread), minus_spread = _mm256_set1_ps(-p.spread);
  const __m256 s0 = _mm256_set1_ps(p.s0), s1 = _mm256_set1_ps(p.s1);
  const __m256 a = _mm256_set1_ps(p.a), b = _mm256_set1_ps(p.b);
  const __m256 rlo = _mm256_set1_ps(p.range_lo), rhi = _mm256_set1_ps(p.range_hi);
  const __m256 inv_w = _mm256_set1_ps(p.inv_bin_width);
  const __m256i last = _mm256_set1_epi32(p.last_bin), reject = _mm256_set1_epi32(p.reject);
  const __m256 iota = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i one = _mm256_set1_epi32(1);
  __m256i valid_acc = _mm256_setzero_si256(), in_range_acc = _mm256_setzero_si256();
  int u = u0;
  for (; u + 16 <= u1; u += 16) {
    __m256i sl[2], q[2], fl[2];
    for (int j = 0; j < 2; ++j) {
      const __m256 fu = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(u + 8 * j)), iota);
      const __m256 tu = _mm256_add_ps(au, _mm256_mul_ps(c, fu));
      const __m256 tv = _mm256_add_ps(av, _mm256_mul_ps(s, fu));
      const __m256 inside = kInside
                                ? _mm256_castsi256_ps(_mm256_set1_epi32(-1))
                                : _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(tu, zero, _CMP_GE_OQ),
                                                              _mm256_cmp_ps(tu, width, _CMP_LT_OQ)),
                                                _mm256_and_ps(_mm256_cmp_ps(tv, first, _CMP_GE_OQ),
                                                              _mm256_cmp_ps(tv, rows, _CMP_LT_OQ)));
      q[j] = _mm256_cvttps_epi32(tu);
      const __m256 r = _mm256_cvtepi32_ps(_mm256_cvttps_epi32(tv));
      const __m256 d = LoadAsFloat(row + u + 8 * j);
      const __m256 valid = _mm256_and_ps(inside, _mm256_and_ps(_mm256_cmp_ps(d, zero, _CMP_GT_OQ),
                                                               _mm256_cmp_ps(d, fmax, _CMP_LE_OQ)));
      const __m256 e = _mm256_sub_ps(_mm256_sub_ps(r, fk), _mm256_mul_ps(inc, d));
      const __m256 floor =
          _mm256_and_ps(valid, _mm256_and_ps(_mm256_cmp_ps(e, minus_spread, _CMP_GE_OQ),
                                             _mm256_cmp_ps(e, spread, _CMP_LE_OQ)));
      const __m256 sv = _mm256_add_ps(s0, _mm256_mul_ps(s1, r));
      const __m256 in_band = _mm256_and_ps(_mm256_cmp_ps(_mm256_mul_ps(a, d), sv, _CMP_LE_OQ),
                                           _mm256_cmp_ps(sv, _mm256_mul_ps(b, d), _CMP_LE_OQ));
      const __m256 in_range = _mm256_andnot_ps(
          floor, _mm256_and_ps(inside, _mm256_and_ps(_mm256_cmp_ps(d, rlo, _CMP_GE_OQ),
                                                     _mm256_cmp_ps(d, rhi, _CMP_LT_OQ))));
      const __m256 keep = _mm256_and_ps(in_range, in_band);
      valid_acc = _mm256_sub_epi32(valid_acc, _mm256_castps_si256(valid));
      in_range_acc = _mm256_sub_epi32(in_range_acc, _mm256_castps_si256(in_range));
      // Same clamp as the generic kernel: x = d > rlo ? d : rlo, then x < rhi ? x : rlo.
      __m256 x = _mm256_blendv_ps(rlo, d, _mm256_cmp_ps(d, rlo, _CMP_GT_OQ));
      x = _mm256_blendv_ps(rlo, x, _mm256_cmp_ps(x, rhi, _CMP_LT_OQ));
      __m256i bin = _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_sub_ps(x, rlo), inv_w));
      bin = _mm256_min_epi32(bin, last);
      sl[j] = _mm256_blendv_epi8(reject, bin, _mm256_castps_si256(keep));
      fl[j] = _mm256_and_si256(_mm256_castps_si256(floor), one);
    }
    // 2 x 8 int32 -> 16 int16 in order -> 16 bytes.
    const __m256i s16 = _mm256_permute4x64_epi64(_mm256_packs_epi32(sl[0], sl[1]), 0xd8);
    const __m256i q16 = _mm256_permute4x64_epi64(_mm256_packs_epi32(q[0], q[1]), 0xd8);
    const __m256i f16 = _mm256_permute4x64_epi64(_mm256_packs_epi32(fl[0], fl[1]), 0xd8);
    _mm_storeu_si128(
        reinterpret_cast<__m128i*>(slot + u),
        _mm_packus_epi16(_mm256_castsi256_si128(s16), _mm256_extracti128_si256(s16, 1)));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dest + u), q16);
    _mm_storeu_si128(
        reinterpret_cast<__m128i*>(floor_mask + u),
        _mm_packus_epi16(_mm256_castsi256_si128(f16), _mm256_extracti128_si256(f16, 1)));
  }
  alignas(32) std::int32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), valid_acc);
  for (int k = 0; k < 8; ++k) counts.valid += lanes[k];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), in_range_acc);
  for (int k = 0; k < 8; ++k) counts.in_range += lanes[k];
  ClassifyRotated(row, u, u1, p, slot, dest, floor_mask, counts);
}
#endif

// Pixels [i0, i1) of [u0, u1) are known to land inside.
template <typename T>
void ClassifyRotatedRow(const T* row, int u0, int i0, int i1, int u1, const RotatedRow& p,
                        std::uint8_t* slot, std::int16_t* dest, std::uint8_t* floor_mask,
                        RowCounts& counts) {
#if XHMAP_XH_X86
  if (HaveAvx2()) {
    ClassifyRotatedAvx2<false>(row, u0, i0, p, slot, dest, floor_mask, counts);
    ClassifyRotatedAvx2<true>(row, i0, i1, p, slot, dest, floor_mask, counts);
    ClassifyRotatedAvx2<false>(row, i1, u1, p, slot, dest, floor_mask, counts);
    return;
  }
#endif
  ClassifyRotated(row, u0, u1, p, slot, dest, floor_mask, counts);
}

// ceil for values well inside the int range (no library call).
int CeilToInt(double x) {
  const int i = static_cast<int>(x);
  return i + (static_cast<double>(i) < x ? 1 : 0);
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

#if defined(__SSE2__)
// Adds the kept pixels of 16 consecutive pixels that all lie in 'band',
// lane 0 at 'offset' columns from the band's first column: one distinct
// slot value at a time, a compare gives its pixels and byte sums give
// their number and column offsets. Obstacle surfaces give runs of equal
// slots, so this is one or two rounds for most chunks.
template <typename T>
inline void ScatterChunk(__m128i v, unsigned left, const std::uint8_t* slot, const T* row, int band,
                         int offset, const CellSums& cells) {
  const __m128i zero = _mm_setzero_si128();
  const __m128i ones = _mm_set1_epi8(1);
  const __m128i lane = _mm_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  while (left != 0) {
    const std::uint8_t s = slot[__builtin_ctz(left)];
    const __m128i eq = _mm_cmpeq_epi8(v, _mm_set1_epi8(static_cast<char>(s)));
    left &= ~static_cast<unsigned>(_mm_movemask_epi8(eq));
    const __m128i n2 = _mm_sad_epu8(_mm_and_si128(eq, ones), zero);
    const __m128i k2 = _mm_sad_epu8(_mm_and_si128(eq, lane), zero);
    const int n = _mm_cvtsi128_si32(n2) + _mm_extract_epi16(n2, 4);
    const int k = _mm_cvtsi128_si32(k2) + _mm_extract_epi16(k2, 4);
    const std::size_t i = static_cast<std::size_t>(band) * cells.levels + s;
    cells.count[i] += static_cast<std::uint32_t>(n);
    cells.offset[i] += static_cast<std::uint64_t>(k + n * offset);
    if constexpr (std::is_same_v<T, float>) {
      const __m128i lo = _mm_unpacklo_epi8(eq, eq);
      const __m128i hi = _mm_unpackhi_epi8(eq, eq);
      __m128 sum = _mm_and_ps(_mm_loadu_ps(row), _mm_castsi128_ps(_mm_unpacklo_epi16(lo, lo)));
      sum = _mm_add_ps(
          sum, _mm_and_ps(_mm_loadu_ps(row + 4), _mm_castsi128_ps(_mm_unpackhi_epi16(lo, lo))));
      sum = _mm_add_ps(
          sum, _mm_and_ps(_mm_loadu_ps(row + 8), _mm_castsi128_ps(_mm_unpacklo_epi16(hi, hi))));
      sum = _mm_add_ps(
          sum, _mm_and_ps(_mm_loadu_ps(row + 12), _mm_castsi128_ps(_mm_unpackhi_epi16(hi, hi))));
      sum = _mm_add_ps(sum, _mm_movehl_ps(sum, sum));
      sum = _mm_add_ss(sum, _mm_shuffle_ps(sum, sum, 1));
      cells.disparity[i] += _mm_cvtss_f32(sum);
    }  // 8-bit levels are integer disparities: Reduce knows their sum.
  }
}

// Slots of 16 pixels and the mask of the kept ones.
inline __m128i LoadSlots(const std::uint8_t* slot, std::uint8_t reject, unsigned& kept) {
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(slot));
  kept = ~static_cast<unsigned>(
             _mm_movemask_epi8(_mm_cmpeq_epi8(v, _mm_set1_epi8(static_cast<char>(reject))))) &
         0xffffu;
  return v;
}
#endif

#if XHMAP_XH_X86
// The 32-pixel AVX2 form of ScatterChunk.
template <typename T>
__attribute__((target("avx2"))) void ScatterChunk32(__m256i v, unsigned left,
                                                    const std::uint8_t* slot, const T* row,
                                                    int band, int offset, const CellSums& cells) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i ones = _mm256_set1_epi8(1);
  const __m256i lane = _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                        17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  while (left != 0) {
    const std::uint8_t s = slot[__builtin_ctz(left)];
    const __m256i eq = _mm256_cmpeq_epi8(v, _mm256_set1_epi8(static_cast<char>(s)));
    left &= ~static_cast<unsigned>(_mm256_movemask_epi8(eq));
    const __m256i n4 = _mm256_sad_epu8(_mm256_and_si256(eq, ones), zero);
    const __m256i k4 = _mm256_sad_epu8(_mm256_and_si256(eq, lane), zero);
    const __m128i n2 = _mm_add_epi64(_mm256_castsi256_si128(n4), _mm256_extracti128_si256(n4, 1));
    const __m128i k2 = _mm_add_epi64(_mm256_castsi256_si128(k4), _mm256_extracti128_si256(k4, 1));
    const int n = _mm_cvtsi128_si32(n2) + _mm_extract_epi16(n2, 4);
    const int k = _mm_cvtsi128_si32(k2) + _mm_extract_epi16(k2, 4);
    const std::size_t i = static_cast<std::size_t>(band) * cells.levels + s;
    cells.count[i] += static_cast<std::uint32_t>(n);
    cells.offset[i] += static_cast<std::uint64_t>(k + n * offset);
    if constexpr (std::is_same_v<T, float>) {
      const __m128i lo = _mm256_castsi256_si128(eq);
      const __m128i hi = _mm256_extracti128_si256(eq, 1);
      __m256 sum =
          _mm256_and_ps(_mm256_loadu_ps(row), _mm256_castsi256_ps(_mm256_cvtepi8_epi32(lo)));
      sum = _mm256_add_ps(
          sum, _mm256_and_ps(_mm256_loadu_ps(row + 8),
                             _mm256_castsi256_ps(_mm256_cvtepi8_epi32(_mm_srli_si128(lo, 8)))));
      sum = _mm256_add_ps(sum, _mm256_and_ps(_mm256_loadu_ps(row + 16),
                                             _mm256_castsi256_ps(_mm256_cvtepi8_epi32(hi))));
      sum = _mm256_add_ps(
          sum, _mm256_and_ps(_mm256_loadu_ps(row + 24),
                             _mm256_castsi256_ps(_mm256_cvtepi8_epi32(_mm_srli_si128(hi, 8)))));
      __m128 h = _mm_add_ps(_mm256_castps256_ps128(sum), _mm256_extractf128_ps(sum, 1));
      h = _mm_add_ps(h, _mm_movehl_ps(h, h));
      h = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
      cells.disparity[i] += _mm_cvtss_f32(h);
    }
  }
}

// ScatterUpright with 32-pixel chunks.
template <typename T>
__attribute__((target("avx2"))) void ScatterUprightAvx2(const std::uint8_t* slot, const T* row,
                                                        int bands, const int* band_begin,
                                                        std::uint8_t reject,
                                                        const CellSums& cells) {
  const __m256i rejected = _mm256_set1_epi8(static_cast<char>(reject));
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    int u = u0;
    for (; u + 32 <= u1; u += 32) {
      const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slot + u));
      const unsigned kept =
          ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, rejected)));
      if (kept != 0) ScatterChunk32(v, kept, slot + u, row + u, band, u - u0, cells);
    }
    for (; u + 16 <= u1; u += 16) {
      unsigned kept = 0;
      const __m128i v = LoadSlots(slot + u, reject, kept);
      if (kept != 0) ScatterChunk(v, kept, slot + u, row + u, band, u - u0, cells);
    }
    for (; u < u1; ++u) {
      const std::uint8_t s = slot[u];
      if (s != reject) AddPixel(cells, band, s, u - u0, static_cast<double>(row[u]));
    }
  }
}
#endif

// Adds the kept pixels of one upright row, band by band (16 rejected
// pixels, most of a frame, cost one comparison).
template <typename T>
void ScatterUpright(const std::uint8_t* slot, const T* row, int bands, const int* band_begin,
                    std::uint8_t reject, const CellSums& cells) {
#if XHMAP_XH_X86
  if (HaveAvx2()) return ScatterUprightAvx2(slot, row, bands, band_begin, reject, cells);
#endif
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    int u = u0;
#if defined(__SSE2__)
    if (UseSse2()) {
      for (; u + 16 <= u1; u += 16) {
        unsigned kept = 0;
        const __m128i v = LoadSlots(slot + u, reject, kept);
        if (kept != 0) ScatterChunk(v, kept, slot + u, row + u, band, u - u0, cells);
      }
    }
#endif
    for (; u < u1; ++u) {
      const std::uint8_t s = slot[u];
      if (s != reject) AddPixel(cells, band, s, u - u0, static_cast<double>(row[u]));
    }
  }
}

// Floor evidence of one rotated row: each band's floor pixels go to the
// floor bin of the compensated row in the middle of the band's stretch.
struct RotatedFloorEvidence {
  const std::uint8_t* mask;  // per source pixel, 1 = floor
  double av;                 // tv = av + sin_a u
  double sin_a;
  int first_row;
  int rows;
  const int* floor_bin_of_row;
  std::uint32_t* floor_counts;  // the XH-map's, [band * bins + bin]
  int bins;
  std::int64_t* total;
};

// As ScatterUpright for a rotated row: pixel u goes to column dest[u]. The
// source row is walked in the stretches that map to one compensated band
// (column q = floor(au + c u) starts band b at u = ceil((begin(b) - au) / c));
// 16 pixels whose columns are consecutive and in that band take the chunk
// path, others (band edges, the rare column skip) go pixel by pixel with
// their own column. The stretches also give the floor evidence.
template <typename T>
void ScatterRotated(const std::uint8_t* slot, const std::int16_t* dest, const T* row, int u0,
                    int u1, double au, double inv_cos, int width, int bands,
                    const std::uint8_t* band_of_column, const int* band_begin, std::uint8_t reject,
                    const CellSums& cells, const RotatedFloorEvidence& floor) {
  auto one = [&](int u) {
    const std::uint8_t s = slot[u];
    if (s == reject) return;
    const int q = dest[u];
    const int band = band_of_column[q];
    AddPixel(cells, band, s, q - band_begin[band], static_cast<double>(row[u]));
  };
  int u = u0;
  for (int band = 0; band < bands && u < u1; ++band) {
    const int start = u;
    const int end =
        band + 1 == bands ? u1 : std::min(u1, CeilToInt((band_begin[band + 1] - au) * inv_cos));
    unsigned floor_pixels = 0;
#if defined(__SSE2__)
    __m128i floor_sum = _mm_setzero_si128();
    for (; UseSse2() && u + 16 <= end; u += 16) {
      floor_sum = _mm_add_epi64(
          floor_sum, _mm_sad_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(floor.mask + u)),
                                  _mm_setzero_si128()));
      unsigned kept = 0;
      const __m128i v = LoadSlots(slot + u, reject, kept);
      if (kept == 0) continue;
      const int q0 = dest[u];
      const int q15 = dest[u + 15];
      if (q15 - q0 == 15 && q0 >= 0 && q15 < width && band_of_column[q0] == band &&
          band_of_column[q15] == band) {
        ScatterChunk(v, kept, slot + u, row + u, band, q0 - band_begin[band], cells);
      } else {
        for (int k = 0; k < 16; ++k) one(u + k);
      }
    }
    floor_pixels +=
        static_cast<unsigned>(_mm_cvtsi128_si32(floor_sum) + _mm_extract_epi16(floor_sum, 4));
#endif
    for (; u < end; ++u) {
      floor_pixels += floor.mask[u];
      one(u);
    }
    if (floor_pixels == 0) continue;
    *floor.total += floor_pixels;
    const int mid_row = static_cast<int>(floor.av + floor.sin_a * 0.5 * (start + end - 1));
    if (mid_row < floor.first_row || mid_row >= floor.rows) continue;
    const int bin = floor.floor_bin_of_row[mid_row];
    if (bin >= 0)
      floor.floor_counts[static_cast<std::size_t>(band) * floor.bins + bin] += floor_pixels;
  }
  for (; u < u1; ++u) {
    *floor.total += floor.mask[u];
    one(u);
  }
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

// Shrinks [i0, i1) to the u where lo + m <= p + q u <= hi - m: those land
// inside for sure (m covers the float rounding of the kernels).
void InnerRange(double p, double q, double lo, double hi, int& i0, int& i1) {
  constexpr double m = 0.01;
  if (q == 0.0) {
    if (!(p >= lo + m && p <= hi - m)) i1 = i0;
    return;
  }
  double a = (lo + m - p) / q;
  double b = (hi - m - p) / q;
  if (q < 0.0) std::swap(a, b);
  i0 = std::max(i0, static_cast<int>(std::ceil(std::max(a, -1e9))));
  i1 = std::min(i1, static_cast<int>(std::floor(std::min(b, 1e9))) + 1);
  if (i1 < i0) i1 = i0;
}

}  // namespace

void internal::SetKernelsForTesting(internal::Kernels kernels) { g_kernels = kernels; }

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
    floor_bin_of_row_[v] = params.floor_enabled
                               ? l.BinOf(static_cast<float>(FloorDisparityAtRow(params.floor, v)))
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
    const DisparityInterval floor =
        params.floor_enabled ? FloorDisparityInterval(params.floor, v) : DisparityInterval::Empty();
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
    p.floor_k =
        static_cast<float>(params.floor.base_row_px - params.floor.increment_rows_per_px *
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
    int i0 = u0;
    int i1 = u1;
    InnerRange(au, r.cos_a, 0.0, width, i0, i1);
    InnerRange(av, r.sin_a, stats.first_row, rows, i0, i1);
    ClassifyRotatedRow(row, u0, i0, i1, u1, p, slot_.data(), dest_column_.data(),
                       floor_mask_.data(), counts);
    const RotatedFloorEvidence floor{floor_mask_.data(),      av,       r.sin_a,
                                     stats.first_row,         rows,     floor_bin_of_row_.data(),
                                     map.floor_counts.data(), l.bins(), &stats.floor_pixels};
    ScatterRotated(slot_.data(), dest_column_.data(), row, u0, u1, au, inv_cos, width, bands_,
                   band_of_column_.data(), band_begin_.data(), reject, cells, floor);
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
