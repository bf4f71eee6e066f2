#include "services/obstacle/xh/xh_stage.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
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

using internal::RowCounts;

// Per (band, level) sums of the kept pixels: count, sum of (u - band
// begin), sum of d. Layout [band * levels + level].
struct CellSums {
  std::uint32_t* count;
  std::uint64_t* offset;
  double* disparity;
  int levels;
  // 32 per-lane counts per cell, [cell * 32 + lane], for chunks that start
  // a band (AVX-512 kernels): their count and column offsets are summed
  // once per frame.
  std::uint16_t* lanes;
};

using internal::KeptChunk;

// When no 32-column chunk spans two bands, the AVX2 kernels do a chunk's
// whole work: floor pixels counted per chunk (chunk u / 32) while the
// masks are in registers, and the kept pixels added to the cells in a
// second pass over the chunks that have any. Other layouts, other kernels
// and row tails count floor pixels per column and leave the kept pixels to
// ScatterUpright.
struct ChunkWork {
  std::uint32_t* floor = nullptr;         // floor pixels per chunk
  const std::uint8_t* band = nullptr;     // band of each chunk
  const std::uint16_t* offset = nullptr;  // its first column minus the band's
  KeptChunk* kept = nullptr;              // room for every chunk of a row
  const CellSums* cells = nullptr;
};

struct UprightRowF32 {
  float floor_lo, floor_hi;
  float keep_lo, keep_hi;
  float range_lo, range_hi;
  float inv_bin_width;
  int last_bin;
  int reject;
  const ChunkWork* chunks = nullptr;  // see ChunkWork
};

struct UprightRowU8 {
  std::uint8_t floor_lo, floor_hi;
  std::uint8_t keep_lo, keep_hi;
  std::uint8_t range_lo, range_hi;
  std::uint8_t reject;
  const ChunkWork* chunks = nullptr;  // see ChunkWork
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
// One slot value of a kept chunk: its pixels' count, column offsets and (for
// float input) disparities added to its cell; returns the mask of those
// pixels. Slot 255 matches no pixel and adds zeros to a real cell, so the
// caller need not test whether any pixels are left.
template <typename T>
__attribute__((target("avx2"), always_inline)) inline unsigned AddSlot(
    std::uint8_t s, __m256i bytes, const __m256i* lanes, const T* row, std::size_t cell_row,
    int offset, const CellSums& cells) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i lane = _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                        17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  const __m256i eq = _mm256_cmpeq_epi8(bytes, _mm256_set1_epi8(static_cast<char>(s)));
  const unsigned match = static_cast<unsigned>(_mm256_movemask_epi8(eq));
  const __m256i k4 = _mm256_sad_epu8(_mm256_and_si256(eq, lane), zero);
  const __m128i k2 = _mm_add_epi64(_mm256_castsi256_si128(k4), _mm256_extracti128_si256(k4, 1));
  const int n = __builtin_popcount(match);
  const int k = _mm_cvtsi128_si32(k2) + _mm_extract_epi16(k2, 4);
  const int level = std::min<int>(s, cells.levels - 1);
  const std::size_t i = cell_row + static_cast<std::size_t>(level);
  cells.count[i] += static_cast<std::uint32_t>(n);
  cells.offset[i] += static_cast<std::uint64_t>(k + n * offset);
  if constexpr (std::is_same_v<T, float>) {
    const __m256i s32 = _mm256_set1_epi32(s);
    __m256 sum = _mm256_and_ps(_mm256_loadu_ps(row),
                               _mm256_castsi256_ps(_mm256_cmpeq_epi32(lanes[0], s32)));
    for (int j = 1; j < 4; ++j) {
      sum = _mm256_add_ps(sum, _mm256_and_ps(_mm256_loadu_ps(row + 8 * j),
                                             _mm256_castsi256_ps(_mm256_cmpeq_epi32(lanes[j], s32))));
    }
    __m128 h = _mm_add_ps(_mm256_castps256_ps128(sum), _mm256_extractf128_ps(sum, 1));
    h = _mm_add_ps(h, _mm_movehl_ps(h, h));
    h = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
    cells.disparity[i] += _mm_cvtss_f32(h);
  }
  return match;
}

// Lists chunk c for the second pass when any of its 32 slots is not
// 'reject', without a branch: a chunk that keeps nothing leaves 'count' as
// it is, and the next chunk overwrites its entry.
__attribute__((target("avx2"), always_inline)) inline void ListChunk(const ChunkWork& work, int c,
                                                                     __m256i slots, __m256i reject,
                                                                     int& count) {
  const unsigned kept =
      ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(slots, reject)));
  KeptChunk& entry = work.kept[count];
  _mm256_store_si256(reinterpret_cast<__m256i*>(entry.slots), slots);
  entry.mask = kept;
  entry.chunk = c;
  count += kept != 0;
}

// The second pass: the kept pixels of the 'count' chunks listed in
// work.kept. Two slot values per chunk are taken without a test (most
// chunks hold one or two: an obstacle's surface and its noise), so that
// the branch predictor only meets the rarer chunks with more.
template <typename T>
__attribute__((target("avx2,bmi"))) void AddKeptChunks(const ChunkWork& work, int count,
                                                       const T* row) {
  const CellSums& cells = *work.cells;
  for (int e = 0; e < count; ++e) {
    const KeptChunk& kc = work.kept[e];
    const int c = kc.chunk;
    const T* r = row + 32 * c;
    const std::size_t cell_row = static_cast<std::size_t>(work.band[c]) * cells.levels;
    const int offset = work.offset[c];
    const __m256i bytes = _mm256_load_si256(reinterpret_cast<const __m256i*>(kc.slots));
    __m256i lanes[4];
    if constexpr (std::is_same_v<T, float>) {
      for (int j = 0; j < 4; ++j) {
        lanes[j] = _mm256_cvtepu8_epi32(
            _mm_loadl_epi64(reinterpret_cast<const __m128i*>(kc.slots + 8 * j)));
      }
    }
    unsigned left = kc.mask;
    // _tzcnt_u32(0) is 32: the 255 after the slots.
    left &= ~AddSlot(kc.slots[_tzcnt_u32(left)], bytes, lanes, r, cell_row, offset, cells);
    left &= ~AddSlot(kc.slots[_tzcnt_u32(left)], bytes, lanes, r, cell_row, offset, cells);
    while (left != 0) {
      left &= ~AddSlot(kc.slots[_tzcnt_u32(left)], bytes, lanes, r, cell_row, offset, cells);
    }
  }
}

// The bits of a float as an int32.
std::int32_t FloatBits(float f) {
  std::int32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  return bits;
}

// AVX2 versions of the two kernels above, 32 pixels per step; the rest of
// the row goes to the generic kernel.
//
// The float kernel compares the disparities' bits as int32, which spreads
// the compares over all vector ALUs: for floats above 0 the bits order as
// the values do, every negative float (and -0) has negative bits, and a
// NaN's bits lie above +Inf's. Each interval below has a lower bound above
// 0 and a finite upper bound, so 'bits within [lo, hi]' is exactly 'd
// within [lo, hi]', and a floor match is a valid pixel.
__attribute__((target("avx2"))) void ClassifyUprightRowF32Avx2(const float* __restrict row, int n,
                                                               const UprightRowF32& p,
                                                               std::uint8_t* __restrict slot,
                                                               std::uint16_t* __restrict floor_col,
                                                               RowCounts& counts) {
  // d >= lo  <=>  bits > bits(lo) - 1;  d <= hi  <=>  bits(hi) + 1 > bits.
  const float denorm_min = std::numeric_limits<float>::denorm_min();
  const __m256i zero = _mm256_setzero_si256();
  const __m256i inf = _mm256_set1_epi32(FloatBits(kFloatInf));
  const __m256i flo = _mm256_set1_epi32(FloatBits(std::max(p.floor_lo, denorm_min)) - 1);
  const __m256i fhi = _mm256_set1_epi32(FloatBits(std::min(p.floor_hi, kFloatMax)) + 1);
  const __m256i klo = _mm256_set1_epi32(FloatBits(p.keep_lo) - 1);
  const __m256i khi = _mm256_set1_epi32(FloatBits(p.keep_hi) + 1);
  const __m256i rlo = _mm256_set1_epi32(FloatBits(p.range_lo) - 1);
  const __m256i rhi = _mm256_set1_epi32(FloatBits(p.range_hi));  // d < hi
  const __m256 range_lo = _mm256_set1_ps(p.range_lo);
  const __m256 inv_w = _mm256_set1_ps(p.inv_bin_width);
  const __m256i last = _mm256_set1_epi32(p.last_bin);
  const __m256i reject = _mm256_set1_epi32(p.reject);
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  __m256i valid_acc = _mm256_setzero_si256();
  __m256i in_range_acc = _mm256_setzero_si256();
  int u = 0;
  int kept_chunks = 0;
  for (; u + 32 <= n; u += 32) {
    __m256i s[4];
    __m256i f[4];
    for (int j = 0; j < 4; ++j) {
      const __m256 d = _mm256_loadu_ps(row + u + 8 * j);
      const __m256i bits = _mm256_castps_si256(d);
      const __m256i valid =
          _mm256_and_si256(_mm256_cmpgt_epi32(bits, zero), _mm256_cmpgt_epi32(inf, bits));
      const __m256i floor =
          _mm256_and_si256(_mm256_cmpgt_epi32(bits, flo), _mm256_cmpgt_epi32(fhi, bits));
      const __m256i in_range = _mm256_andnot_si256(
          floor, _mm256_and_si256(_mm256_cmpgt_epi32(bits, rlo), _mm256_cmpgt_epi32(rhi, bits)));
      const __m256i keep = _mm256_andnot_si256(
          floor, _mm256_and_si256(_mm256_cmpgt_epi32(bits, klo), _mm256_cmpgt_epi32(khi, bits)));
      valid_acc = _mm256_sub_epi32(valid_acc, valid);
      in_range_acc = _mm256_sub_epi32(in_range_acc, in_range);
      // Only kept pixels' bins are used, and those lie in the range.
      __m256i bin = _mm256_cvttps_epi32(_mm256_mul_ps(_mm256_sub_ps(d, range_lo), inv_w));
      bin = _mm256_min_epi32(bin, last);
      s[j] = _mm256_blendv_epi8(reject, bin, keep);
      f[j] = floor;
    }
    // 4 x 8 int32 -> 32 bytes; packs work per 128-bit lane, so reorder.
    const __m256i s01 = _mm256_packs_epi32(s[0], s[1]);
    const __m256i s23 = _mm256_packs_epi32(s[2], s[3]);
    const __m256i bytes = _mm256_permutevar8x32_epi32(_mm256_packus_epi16(s01, s23), order);
    if (p.chunks != nullptr) {
      // One popcount for the chunk's floor, on the scalar units.
      const unsigned m = static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[0]))) |
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[1])))
                             << 8 |
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[2])))
                             << 16 |
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[3])))
                             << 24;
      const int c = u >> 5;
      p.chunks->floor[c] += static_cast<std::uint32_t>(__builtin_popcount(m));
      ListChunk(*p.chunks, c, bytes, _mm256_set1_epi8(static_cast<char>(p.reject)), kept_chunks);
      continue;
    }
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
  if (u < n) ClassifyUprightRowF32Generic(row, u, n, p, slot, floor_col, counts);
  if (p.chunks != nullptr) AddKeptChunks(*p.chunks, kept_chunks, row);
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
  int kept_chunks = 0;
  for (; u + 32 <= n; u += 32) {
    const __m256i d = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + u));
    const __m256i floor = InsideU8(d, flo, fhi);
    const __m256i in_range = _mm256_andnot_si256(floor, InsideU8(d, rlo, rhi));
    const __m256i keep = _mm256_andnot_si256(floor, InsideU8(d, klo, khi));
    const __m256i s = _mm256_blendv_epi8(reject, _mm256_sub_epi8(d, rlo), keep);
    const __m256i valid = _mm256_andnot_si256(_mm256_cmpeq_epi8(d, zero), ones);
    valid_acc = _mm256_add_epi64(valid_acc, _mm256_sad_epu8(valid, zero));
    in_range_acc =
        _mm256_add_epi64(in_range_acc, _mm256_sad_epu8(_mm256_and_si256(in_range, ones), zero));
    if (p.chunks != nullptr) {
      const int c = u >> 5;
      p.chunks->floor[c] += static_cast<std::uint32_t>(
          __builtin_popcount(static_cast<unsigned>(_mm256_movemask_epi8(floor))));
      ListChunk(*p.chunks, c, s, reject, kept_chunks);
      continue;
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(slot + u), s);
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
  if (u < n) ClassifyUprightRowU8Generic(row, u, n, p, slot, floor_col, counts);
  if (p.chunks != nullptr) AddKeptChunks(*p.chunks, kept_chunks, row);
}

#endif

#if XHMAP_XH_X86
#define XHMAP_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512dq")))
// GCC 12 warns about its own AVX-512 intrinsics (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

// AVX-512 versions of the upright kernels: compares give lane masks that
// chain into the next compare, and counts are popcounts of the masks.
XHMAP_AVX512 void ClassifyUprightRowF32Avx512(const float* __restrict row, int n,
                                              const UprightRowF32& p, std::uint8_t* __restrict slot,
                                              std::uint16_t* __restrict floor_col,
                                              RowCounts& counts) {
  const __m512 zero = _mm512_setzero_ps(), fmax = _mm512_set1_ps(kFloatMax);
  const __m512 flo = _mm512_set1_ps(p.floor_lo), fhi = _mm512_set1_ps(p.floor_hi);
  const __m512 klo = _mm512_set1_ps(p.keep_lo), khi = _mm512_set1_ps(p.keep_hi);
  const __m512 rlo = _mm512_set1_ps(p.range_lo), rhi = _mm512_set1_ps(p.range_hi);
  const __m512 inv_w = _mm512_set1_ps(p.inv_bin_width);
  const __m512i last = _mm512_set1_epi32(p.last_bin), reject = _mm512_set1_epi32(p.reject);
  const __m512i one = _mm512_set1_epi16(1);
  std::int64_t valid_count = 0, in_range_count = 0;
  int u = 0;
  for (; u + 32 <= n; u += 32) {
    __mmask16 floor[2];
    for (int j = 0; j < 2; ++j) {
      const __m512 d = _mm512_loadu_ps(row + u + 16 * j);
      __mmask16 valid = _mm512_cmp_ps_mask(d, zero, _CMP_GT_OQ);
      valid = _mm512_mask_cmp_ps_mask(valid, d, fmax, _CMP_LE_OQ);
      __mmask16 f = _mm512_mask_cmp_ps_mask(valid, d, flo, _CMP_GE_OQ);
      f = _mm512_mask_cmp_ps_mask(f, d, fhi, _CMP_LE_OQ);
      // Keep bounds lie inside the range, so kept pixels are in range.
      __mmask16 in_range = _mm512_mask_cmp_ps_mask(static_cast<__mmask16>(~f), d, rlo, _CMP_GE_OQ);
      in_range = _mm512_mask_cmp_ps_mask(in_range, d, rhi, _CMP_LT_OQ);
      __mmask16 keep = _mm512_mask_cmp_ps_mask(in_range, d, klo, _CMP_GE_OQ);
      keep = _mm512_mask_cmp_ps_mask(keep, d, khi, _CMP_LE_OQ);
      __m512i bin = _mm512_cvttps_epi32(_mm512_mul_ps(_mm512_sub_ps(d, rlo), inv_w));
      bin = _mm512_min_epi32(bin, last);
      const __m512i s = _mm512_mask_blend_epi32(keep, reject, bin);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(slot + u + 16 * j), _mm512_cvtepi32_epi8(s));
      valid_count += __builtin_popcount(valid);
      in_range_count += __builtin_popcount(in_range);
      floor[j] = f;
    }
    const __mmask32 f32 =
        static_cast<__mmask32>(floor[0]) | (static_cast<__mmask32>(floor[1]) << 16);
    __m512i* c = reinterpret_cast<__m512i*>(floor_col + u);
    const __m512i columns = _mm512_loadu_si512(c);
    _mm512_storeu_si512(c, _mm512_mask_add_epi16(columns, f32, columns, one));
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
  if (u < n) ClassifyUprightRowF32Generic(row, u, n, p, slot, floor_col, counts);
}

XHMAP_AVX512 void ClassifyUprightRowU8Avx512(const std::uint8_t* __restrict row, int n,
                                             const UprightRowU8& p, std::uint8_t* __restrict slot,
                                             std::uint16_t* __restrict floor_col,
                                             RowCounts& counts) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i flo = _mm512_set1_epi8(static_cast<char>(p.floor_lo));
  const __m512i fhi = _mm512_set1_epi8(static_cast<char>(p.floor_hi));
  const __m512i klo = _mm512_set1_epi8(static_cast<char>(p.keep_lo));
  const __m512i khi = _mm512_set1_epi8(static_cast<char>(p.keep_hi));
  const __m512i rlo = _mm512_set1_epi8(static_cast<char>(p.range_lo));
  const __m512i rhi = _mm512_set1_epi8(static_cast<char>(p.range_hi));
  const __m512i reject = _mm512_set1_epi8(static_cast<char>(p.reject));
  const __m512i one = _mm512_set1_epi16(1);
  std::int64_t valid_count = 0, in_range_count = 0;
  int u = 0;
  for (; u + 64 <= n; u += 64) {
    const __m512i d = _mm512_loadu_si512(row + u);
    // Bounds are >= 1, so 0 (no match) is never floor, in range or kept;
    // keep bounds lie inside the range.
    const __mmask64 floor = _mm512_mask_cmple_epu8_mask(_mm512_cmpge_epu8_mask(d, flo), d, fhi);
    const __mmask64 in_range = _mm512_mask_cmple_epu8_mask(
        _mm512_mask_cmpge_epu8_mask(static_cast<__mmask64>(~floor), d, rlo), d, rhi);
    const __mmask64 keep =
        _mm512_mask_cmple_epu8_mask(_mm512_mask_cmpge_epu8_mask(in_range, d, klo), d, khi);
    _mm512_storeu_si512(slot + u, _mm512_mask_blend_epi8(keep, reject, _mm512_sub_epi8(d, rlo)));
    valid_count += __builtin_popcountll(_mm512_cmpneq_epu8_mask(d, zero));
    in_range_count += __builtin_popcountll(in_range);
    __m512i* c0 = reinterpret_cast<__m512i*>(floor_col + u);
    __m512i* c1 = reinterpret_cast<__m512i*>(floor_col + u + 32);
    const __m512i a = _mm512_loadu_si512(c0);
    const __m512i b = _mm512_loadu_si512(c1);
    _mm512_storeu_si512(c0, _mm512_mask_add_epi16(a, static_cast<__mmask32>(floor), a, one));
    _mm512_storeu_si512(c1, _mm512_mask_add_epi16(b, static_cast<__mmask32>(floor >> 32), b, one));
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
  if (u < n) ClassifyUprightRowU8Generic(row, u, n, p, slot, floor_col, counts);
}
#pragma GCC diagnostic pop
#endif

std::atomic<internal::Kernels> g_kernels{internal::Kernels::kBest};

#if XHMAP_XH_X86
bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  const internal::Kernels k = g_kernels.load(std::memory_order_relaxed);
  return have && (k == internal::Kernels::kBest || k == internal::Kernels::kAvx2);
}

bool HaveAvx512() {
  static const bool have = __builtin_cpu_supports("avx512f") &&
                           __builtin_cpu_supports("avx512bw") &&
                           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
  return have && g_kernels.load(std::memory_order_relaxed) == internal::Kernels::kBest;
}
#endif

// SSE2 is part of x86-64; the portable loops can still be chosen (tests).
bool UseSse2() { return g_kernels.load(std::memory_order_relaxed) != internal::Kernels::kPortable; }

// Classifies one row; returns the first column whose kept pixels are still
// to be added to the cells (0 unless a kernel did the chunks' work).
int ClassifyUprightRow(const float* row, int n, const UprightRowF32& p, std::uint8_t* slot,
                       std::uint16_t* floor_col, RowCounts& counts) {
#if XHMAP_XH_X86
  if (HaveAvx512()) {
    ClassifyUprightRowF32Avx512(row, n, p, slot, floor_col, counts);
    return 0;
  }
  if (HaveAvx2()) {
    ClassifyUprightRowF32Avx2(row, n, p, slot, floor_col, counts);
    return p.chunks != nullptr ? n / 32 * 32 : 0;
  }
#endif
  ClassifyUprightRowF32Generic(row, 0, n, p, slot, floor_col, counts);
  return 0;
}

int ClassifyUprightRow(const std::uint8_t* row, int n, const UprightRowU8& p, std::uint8_t* slot,
                       std::uint16_t* floor_col, RowCounts& counts) {
#if XHMAP_XH_X86
  if (HaveAvx512()) {
    ClassifyUprightRowU8Avx512(row, n, p, slot, floor_col, counts);
    return 0;
  }
  if (HaveAvx2()) {
    ClassifyUprightRowU8Avx2(row, n, p, slot, floor_col, counts);
    return p.chunks != nullptr ? n / 32 * 32 : 0;
  }
#endif
  ClassifyUprightRowU8Generic(row, 0, n, p, slot, floor_col, counts);
  return 0;
}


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
// The 32-pixel AVX2 form of ScatterChunk: AddSlot for each slot value.
template <typename T>
__attribute__((target("avx2"))) void ScatterChunk32(__m256i v, unsigned left,
                                                    const std::uint8_t* slot, const T* row,
                                                    int band, int offset, const CellSums& cells) {
  __m256i lanes[4];
  if constexpr (std::is_same_v<T, float>) {
    for (int j = 0; j < 4; ++j) {
      lanes[j] = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(slot + 8 * j)));
    }
  }
  const std::size_t cell_row = static_cast<std::size_t>(band) * cells.levels;
  while (left != 0) {
    left &= ~AddSlot(slot[__builtin_ctz(left)], v, lanes, row, cell_row, offset, cells);
  }
}

// ScatterUpright's band loop with 32-pixel chunks, 'chunk32' adding one
// (AVX2 or AVX-512; inlined into each).
template <typename T, typename Chunk32>
inline __attribute__((always_inline)) void ScatterUprightWith(
    const std::uint8_t* slot, const T* row, int from, int bands, const int* band_begin,
    std::uint8_t reject, const CellSums& cells, Chunk32 chunk32) {
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    if (u1 <= from) continue;
    int u = std::max(u0, from);
    for (; u + 32 <= u1; u += 32) chunk32(slot + u, row + u, band, u - u0);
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

template <typename T>
__attribute__((target("avx2"))) void ScatterUprightAvx2(const std::uint8_t* slot, const T* row,
                                                        int from, int bands,
                                                        const int* band_begin,
                                                        std::uint8_t reject,
                                                        const CellSums& cells) {
  const __m256i rejected = _mm256_set1_epi8(static_cast<char>(reject));
  ScatterUprightWith(
      slot, row, from, bands, band_begin, reject, cells,
      [&](const std::uint8_t* s, const T* r, int band, int offset) __attribute__((target("avx2"))) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s));
        const unsigned kept =
            ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, rejected)));
        if (kept != 0) ScatterChunk32(v, kept, s, r, band, offset, cells);
      });
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// ScatterChunk32 with mask registers: a compare gives the lanes of one
// slot value, popcount their number, and masked loads their disparities.
template <typename T>
XHMAP_AVX512 inline void ScatterChunk32Avx512(__m256i v, __mmask32 left, const std::uint8_t* slot,
                                              const T* row, int band, int offset,
                                              const CellSums& cells) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i lane = _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                        17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  while (left != 0) {
    const std::uint8_t s = slot[__builtin_ctz(left)];
    const __mmask32 eq = _mm256_cmpeq_epi8_mask(v, _mm256_set1_epi8(static_cast<char>(s)));
    left &= ~eq;
    const std::size_t i = static_cast<std::size_t>(band) * cells.levels + s;
    if (offset == 0) {
      // One masked add of 32 lane counts.
      __m512i* c = reinterpret_cast<__m512i*>(cells.lanes + 32 * i);
      const __m512i counts = _mm512_loadu_si512(c);
      _mm512_storeu_si512(c, _mm512_mask_add_epi16(counts, eq, counts, _mm512_set1_epi16(1)));
    } else {
      const int n = __builtin_popcount(eq);
      const __m256i k4 = _mm256_sad_epu8(_mm256_maskz_mov_epi8(eq, lane), zero);
      const __m128i k2 = _mm_add_epi64(_mm256_castsi256_si128(k4), _mm256_extracti128_si256(k4, 1));
      const int k =
          static_cast<int>(_mm_cvtsi128_si64(_mm_add_epi64(k2, _mm_unpackhi_epi64(k2, k2))));
      cells.count[i] += static_cast<std::uint32_t>(n);
      cells.offset[i] += static_cast<std::uint64_t>(k + n * offset);
    }
    if constexpr (std::is_same_v<T, float>) {
      const __m512 sum =
          _mm512_add_ps(_mm512_maskz_loadu_ps(static_cast<__mmask16>(eq), row),
                        _mm512_maskz_loadu_ps(static_cast<__mmask16>(eq >> 16), row + 16));
      __m256 h8 = _mm256_add_ps(_mm512_castps512_ps256(sum), _mm512_extractf32x8_ps(sum, 1));
      __m128 h = _mm_add_ps(_mm256_castps256_ps128(h8), _mm256_extractf128_ps(h8, 1));
      h = _mm_add_ps(h, _mm_movehl_ps(h, h));
      h = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
      cells.disparity[i] += _mm_cvtss_f32(h);
    }
  }
}

template <typename T>
XHMAP_AVX512 void ScatterUprightAvx512(const std::uint8_t* slot, const T* row, int from,
                                       int bands, const int* band_begin, std::uint8_t reject,
                                       const CellSums& cells) {
  const __m256i rejected = _mm256_set1_epi8(static_cast<char>(reject));
  ScatterUprightWith(slot, row, from, bands, band_begin, reject, cells,
                     [&](const std::uint8_t* s, const T* r, int band, int offset) XHMAP_AVX512 {
                       const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s));
                       const __mmask32 kept = _mm256_cmpneq_epi8_mask(v, rejected);
                       if (kept != 0) ScatterChunk32Avx512(v, kept, s, r, band, offset, cells);
                     });
}

// Moves the per-lane counts into the cells' count and column offset sums
// (lane = offset from the band's first column) and zeroes them.
XHMAP_AVX512 void FoldLaneCounts(std::uint16_t* lanes, std::size_t cells, std::uint32_t* count,
                                 std::uint64_t* offset) {
  const __m512i ones = _mm512_set1_epi16(1);
  const __m512i lane =
      _mm512_setr_epi32(0x00010000, 0x00030002, 0x00050004, 0x00070006, 0x00090008, 0x000b000a,
                        0x000d000c, 0x000f000e, 0x00110010, 0x00130012, 0x00150014, 0x00170016,
                        0x00190018, 0x001b001a, 0x001d001c, 0x001f001e);
  for (std::size_t i = 0; i < cells; ++i) {
    __m512i* c = reinterpret_cast<__m512i*>(lanes + 32 * i);
    const __m512i v = _mm512_loadu_si512(c);
    if (_mm512_test_epi16_mask(v, v) == 0) continue;
    count[i] += static_cast<std::uint32_t>(_mm512_reduce_add_epi32(_mm512_madd_epi16(v, ones)));
    offset[i] += static_cast<std::uint64_t>(_mm512_reduce_add_epi32(_mm512_madd_epi16(v, lane)));
    _mm512_storeu_si512(c, _mm512_setzero_si512());
  }
}
#pragma GCC diagnostic pop
#endif

// Adds the kept pixels of one upright row from column 'from' on, band by
// band (16 rejected pixels, most of a frame, cost one comparison).
template <typename T>
void ScatterUpright(const std::uint8_t* slot, const T* row, int from, int bands,
                    const int* band_begin, std::uint8_t reject, const CellSums& cells) {
#if XHMAP_XH_X86
  if (HaveAvx512()) return ScatterUprightAvx512(slot, row, from, bands, band_begin, reject, cells);
  if (HaveAvx2()) return ScatterUprightAvx2(slot, row, from, bands, band_begin, reject, cells);
#endif
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    if (u1 <= from) continue;
    int u = std::max(u0, from);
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

// Sum of n 16-bit column counts, in a loop the compiler vectorises (the
// pointer and count are plain locals, so nothing aliases them).
std::uint32_t SumColumns(const std::uint16_t* __restrict columns, int n) {
  std::uint32_t sum = 0;
  for (int u = 0; u < n; ++u) sum += columns[u];
  return sum;
}

// Nearest-neighbour roll compensation one compensated row at a time, as
// CompensateRoll does it: pixel (u, v) takes the source pixel at
// (lround(us), lround(vs)) of ImageRotation::Inverse. Along a row both are
// linear in u, us = P + c u and vs = Q - s u, so the row is a chain of
// segments of consecutive source pixels: a segment ends where the source
// row lround(vs) steps or the column offset lround(us) - u does. Both step
// along arithmetic progressions, computed per row; a step that falls
// within rounding error of a pixel is settled with the exact formula.
//
// value(u) = lround(base - slope u) along one compensated row.
struct SampleLine {
  SampleLine(double b, double m, int width)
      : base(b),
        slope(m),
        inv_slope(m != 0.0 ? 1.0 / m : 0.0),
        tolerance(m != 0.0 ? 1e-9 / std::abs(m) + 1e-9 : 0.0),
        max_steps(m != 0.0 ? static_cast<int>(std::abs(m) * width) + 2 : 0) {}
  double base;
  double slope;
  double inv_slope;
  double tolerance;  // [px] steps this close to a pixel are checked exactly
  int max_steps;     // no more steps than this fit in a row
};

// out[k] = floor(x_k) + 1, the first pixel past the k-th step of a line
// at x_k = (base - (from + step k)) / slope, clamped to [-1, limit];
// returns whether some x_k below 'width' lies within 'tolerance' of a pixel.
bool StepPixelsGeneric(const SampleLine& line, double from, double step, int k0, int width,
                       int* out) {
  const double limit = width + 1.0;
  int close_calls = 0;
  for (int k = k0; k < line.max_steps; ++k) {
    double x = (line.base - (from + step * k)) * line.inv_slope;
    x = x > -1.0 ? x : -1.0;
    x = x < limit ? x : limit;
    const int below = static_cast<int>(x + 1.0);
    const double fraction = x + 1.0 - below;
    const double distance = fraction < 0.5 ? fraction : 1.0 - fraction;
    close_calls += static_cast<int>(distance <= line.tolerance) & static_cast<int>(x < width);
    out[k] = below;
  }
  return close_calls > 0;
}

#if XHMAP_XH_X86
__attribute__((target("avx2"))) bool StepPixelsAvx2(const SampleLine& line, double from,
                                                    double step, int width, int* out) {
  const __m256d base = _mm256_set1_pd(line.base), inv = _mm256_set1_pd(line.inv_slope);
  const __m256d start = _mm256_set1_pd(from), stride = _mm256_set1_pd(step);
  const __m256d low = _mm256_set1_pd(-1.0), high = _mm256_set1_pd(width + 1.0);
  const __m256d w = _mm256_set1_pd(width), tolerance = _mm256_set1_pd(line.tolerance);
  const __m256d one = _mm256_set1_pd(1.0), sign = _mm256_set1_pd(-0.0);
  __m256d k = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
  const __m256d four = _mm256_set1_pd(4.0);
  int close_calls = 0;
  int i = 0;
  for (; i + 4 <= line.max_steps; i += 4, k = _mm256_add_pd(k, four)) {
    __m256d x =
        _mm256_mul_pd(_mm256_sub_pd(base, _mm256_add_pd(start, _mm256_mul_pd(stride, k))), inv);
    x = _mm256_min_pd(_mm256_max_pd(x, low), high);
    const __m256d nearest = _mm256_round_pd(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const __m256d distance = _mm256_andnot_pd(sign, _mm256_sub_pd(x, nearest));
    const __m256d close = _mm256_and_pd(_mm256_cmp_pd(distance, tolerance, _CMP_LE_OQ),
                                        _mm256_cmp_pd(x, w, _CMP_LT_OQ));
    close_calls |= _mm256_movemask_pd(close);
    const __m128i below = _mm256_cvttpd_epi32(_mm256_add_pd(x, one));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i), below);
  }
  return StepPixelsGeneric(line, from, step, i, width, out) || close_calls != 0;
}
#endif

class RowSampler {
 public:
  static constexpr int kPad = 16;  // spare elements after a row buffer

  // How many rows the row table needs before and after the frame's rows:
  // every source row a compensated pixel of the frame (or the two rows
  // after it) can ask for, from the frame's corners.
  struct Margins {
    int before = 0;
    int after = 0;
  };
  static Margins TableMargins(const ImageRotation& r, int width, int rows) {
    double lo = 0.0, hi = 0.0;
    bool first = true;
    for (const int u : {0, width - 1}) {
      for (const int v : {0, rows - 1}) {
        double us = 0.0, vs = 0.0;
        r.Inverse(u, v, us, vs);
        lo = first ? vs : std::min(lo, vs);
        hi = first ? vs : std::max(hi, vs);
        first = false;
      }
    }
    Margins m;
    m.before = std::max(0, static_cast<int>(-std::floor(lo)) + 4);
    m.after = std::max(0, static_cast<int>(std::ceil(hi)) - rows + 5);
    return m;
  }

  // 'steps' has room for 2 (width + 8) ints; 'row_table' for rows plus the
  // margins' pointers, filled here: the start of each source row, and
  // 'zeros' (width + kPad elements of 0) for rows outside the frame.
  // 'last_row' (width + kPad elements) takes a copy of the frame's last
  // row, which may end where the frame's memory does: every row in the
  // table can be read kPad elements past its end.
  RowSampler(const ImageRotation& r, const cv::Mat& src, const Margins& margins, int* steps,
             const void** row_table, const void* zeros, void* last_row)
      : r_(r),
        width_(src.cols),
        row_steps_(steps),
        offset_steps_(steps + src.cols + 8),
        rows_(row_table + margins.before) {
    for (int i = 0; i < margins.before; ++i) row_table[i] = zeros;
    for (int v = 0; v + 1 < src.rows; ++v) rows_[v] = src.ptr(v);
    if (src.rows > 0) {
      std::memcpy(last_row, src.ptr(src.rows - 1), src.cols * src.elemSize());
      rows_[src.rows - 1] = last_row;
    }
    for (int i = 0; i < margins.after; ++i) rows_[src.rows + i] = zeros;
  }

  // Fills out[0, width) with compensated row v; 'out' has kPad spare
  // elements after width.
  template <typename T>
  void Sample(int v, T* out) const {
    const double dv = v - r_.cy_px;
    // vs(u) = q - s u and offset(u) = lround(us(u)) - u = lround(p - (1 - c) u).
    const SampleLine rows(r_.cy_px + r_.sin_a * r_.cx_px + r_.cos_a * dv, r_.sin_a, width_);
    const SampleLine offsets(r_.cx_px - r_.cos_a * r_.cx_px + r_.sin_a * dv, 1.0 - r_.cos_a,
                             width_);
    Walk w;
    w.row = SourceRow(0, v);
    w.offset = SourceColumn(0, v);
    const int row_steps = Steps(rows, w.row, v, true, row_steps_);
    const int offset_steps = Steps(offsets, w.offset, v, false, offset_steps_);
    // Sentinels past the row: no further step.
    row_steps_[row_steps] = row_steps_[row_steps + 1] = width_ + 1;
    offset_steps_[offset_steps] = width_ + 1;
    w.row_step = rows.slope > 0.0 ? -1 : 1;
    w.offset_step = offsets.slope > 0.0 ? -1 : 1;
    w.next_row = row_steps_;
    w.next_offset = offset_steps_;
#if XHMAP_XH_X86
    if (HaveAvx2()) return SampleSegmentsAvx2(w, out);
#endif
    SampleSegments(w, out);
  }

 private:
  // Where a row's walk stands: the source row and column offset, how they
  // step, and the pixels where they step next.
  struct Walk {
    long row = 0;
    long offset = 0;
    long row_step = 0;
    long offset_step = 0;
    const int* next_row = nullptr;
    const int* next_offset = nullptr;
  };

  // lround without the library call: x - trunc(x) is exact.
  static long RoundHalfAway(double x) {
    const long t = static_cast<long>(x);
    const double f = x - static_cast<double>(t);
    return t + static_cast<long>(f >= 0.5) - static_cast<long>(f <= -0.5);
  }
  long SourceRow(int u, int v) const {
    double us = 0.0, vs = 0.0;
    r_.Inverse(u, v, us, vs);
    return RoundHalfAway(vs);
  }
  long SourceColumn(int u, int v) const {
    double us = 0.0, vs = 0.0;
    r_.Inverse(u, v, us, vs);
    return RoundHalfAway(us) - u;
  }

  // The pixels in (0, width) where the line's value steps on from
  // value(0) = 'first', ascending, into out; returns how many. The k-th
  // step leaves first -/+ k at first -/+ (k + 1/2) (falling / rising).
  int Steps(const SampleLine& line, long first, int v, bool is_row, int* out) const {
    if (line.slope == 0.0) return 0;
    const double step = line.slope > 0.0 ? -1.0 : 1.0;
    const double from = static_cast<double>(first) + 0.5 * step;
#if XHMAP_XH_X86
    const bool close_call = HaveAvx2() ? StepPixelsAvx2(line, from, step, width_, out)
                                       : StepPixelsGeneric(line, from, step, 0, width_, out);
#else
    const bool close_call = StepPixelsGeneric(line, from, step, 0, width_, out);
#endif
    if (close_call) {
      // Settle the steps near a pixel with the per-pixel formula.
      int previous = 0;
      for (int k = 0; k < line.max_steps; ++k) {
        const double x = (line.base - (from + step * k)) * line.inv_slope;
        if (!(x < width_)) break;
        const int nearest = static_cast<int>(std::max(x, 0.0) + 0.5);
        int next = out[k];
        if (std::abs(x - nearest) <= line.tolerance) {
          const long before = first + static_cast<long>(step) * k;
          const long at = is_row ? SourceRow(nearest, v) : SourceColumn(nearest, v);
          next = at == before ? nearest + 1 : nearest;
        }
        next = std::max(next, previous + 1);
        out[k] = next;
        previous = next;
      }
    }
    return static_cast<int>(std::lower_bound(out, out + line.max_steps, width_) - out);
  }

  // out[u0, u1) segment by segment, moving the walk on; 'copy' moves kPad
  // elements. The walk must live in the caller's locals: the copies may
  // alias any memory, so state kept in memory would be reloaded after each.
  template <typename T, typename Copy>
  inline __attribute__((always_inline)) void CopyRange(Walk& w, int u0, int u1, T* out,
                                                       Copy copy) const {
    const int width = width_;
    const void* const* rows = rows_;
    int u = u0;
    while (u < u1) {
      // One run of a constant column offset. Its pixels whose source
      // column lies in the frame, [inner_begin, inner_end), copy whole
      // blocks per segment (every table row can be read kPad elements past
      // its end); the few others, at the frame's sides, go one by one.
      const int run_end = std::min(*w.next_offset, u1);
      const long offset = w.offset;
      const int inner_begin = static_cast<int>(std::clamp<long>(-offset, u, run_end));
      const int inner_end =
          static_cast<int>(std::clamp<long>(width - offset, inner_begin, run_end));
      auto one_by_one = [&](int from, int to) {
        for (int k = from; k < to; ++k) {
          if (k == *w.next_row) {
            w.row += w.row_step;
            ++w.next_row;
          }
          const long c = k + offset;
          out[k] = c >= 0 && c < width ? static_cast<const T*>(rows[w.row])[c] : T(0);
        }
      };
      one_by_one(u, inner_begin);
      // A step at inner_begin itself starts the first segment.
      if (inner_begin < inner_end && *w.next_row == inner_begin) {
        w.row += w.row_step;
        ++w.next_row;
      }
      long row = w.row;
      const long row_step = w.row_step;
      const int* next_row = w.next_row;
      if (inner_begin < inner_end) {
        int k = inner_begin;
        // Segments that end before inner_end, then the one that reaches it.
        while (*next_row < inner_end) {
          const int end = *next_row;
          const T* in = static_cast<const T*>(rows[row]) + offset;
          int b = k;
          do {
            copy(out + b, in + b);
            b += kPad;
          } while (b < end);
          row += row_step;
          ++next_row;
          k = end;
        }
        const T* in = static_cast<const T*>(rows[row]) + offset;
        for (int b = k; b < inner_end; b += kPad) copy(out + b, in + b);
        if (*next_row == inner_end) {
          row += row_step;
          ++next_row;
        }
      }
      w.row = row;
      w.next_row = next_row;
      one_by_one(inner_end, run_end);
      u = run_end;
      if (u == *w.next_offset) {
        w.offset += w.offset_step;
        ++w.next_offset;
      }
    }
  }

  template <typename T>
  static inline __attribute__((always_inline)) void CopyBlock(T* dst, const T* src) {
    std::memcpy(dst, src, kPad * sizeof(T));
  }

  template <typename T>
  void SampleSegments(Walk walk, T* out) const {
    CopyRange(walk, 0, width_, out, CopyBlock<T>);
  }

#if XHMAP_XH_X86
  // The same with 32-byte moves.
  template <typename T>
  __attribute__((target("avx2"))) void SampleSegmentsAvx2(Walk walk, T* out) const {
    CopyRange(
        walk, 0, width_, out, [](T * dst, const T* src) __attribute__((target("avx2"))) {
          if constexpr (kPad * sizeof(T) == 64) {
            const char* from = reinterpret_cast<const char*>(src);
            char* to = reinterpret_cast<char*>(dst);
            const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(from));
            const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(from + 32));
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(to), a);
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(to + 32), b);
          } else {
            std::memcpy(dst, src, kPad * sizeof(T));
          }
        });
  }

#endif

  ImageRotation r_;
  int width_;
  int* row_steps_;
  int* offset_steps_;
  const void** rows_;  // row v of the frame at rows_[v], zeros around
};

}  // namespace

void internal::SetKernelsForTesting(internal::Kernels kernels) { g_kernels = kernels; }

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
    sampler.emplace(params.rotation, disparity, m, segment_steps_.data(), row_table_.data(),
                    zero_row_.data(), last_row_.data());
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
    const DisparityInterval floor =
        params.floor_enabled ? FloorDisparityInterval(params.floor, v) : DisparityInterval::Empty();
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
      from = ClassifyUprightRow(row, width, p, slot_.data(), floor_column_.data(), counts);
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
      from = ClassifyUprightRow(row, width, p, slot_.data(), floor_column_.data(), counts);
    }
    if (from < width) ScatterUpright(slot_.data(), row, from, bands_, band_begin_.data(), reject, cells);
  }
  if (group_bin != -2) flush_floor(group_bin);
}

void XhStage::Reduce(bool integer_levels, XhMap& map) {
  const XhMapLayout& l = map.layout;
#if XHMAP_XH_X86
  if (HaveAvx512()) {
    FoldLaneCounts(lane_count_.data(), cell_count_.size(), cell_count_.data(), cell_offset_.data());
  }
#endif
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
