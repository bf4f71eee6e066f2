// AVX2 row kernels, 32 pixels per step; the rest of a row goes to the
// portable kernels. Each function is compiled for AVX2 (and BMI) by its
// target attribute, so the file builds for any x86-64 CPU and the stage
// runs these only where the CPU has them.

#include "services/obstacle/xh/xh_stage_internal.h"

#if XHMAP_XH_X86
#include <immintrin.h>

#include <cstring>
#include <type_traits>

namespace xhmap::xh::internal {
namespace {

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
    __m256 sum =
        _mm256_and_ps(_mm256_loadu_ps(row), _mm256_castsi256_ps(_mm256_cmpeq_epi32(lanes[0], s32)));
    for (int j = 1; j < 4; ++j) {
      sum =
          _mm256_add_ps(sum, _mm256_and_ps(_mm256_loadu_ps(row + 8 * j),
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
    // _tzcnt_u32(0) is 32: slots[KeptChunk::kNoSlot], 255.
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

// AVX2 versions of the portable classification, 32 pixels per step; the
// rest of the row goes to the portable kernel. With p.chunks they also add
// the whole chunks' kept pixels and return the first column they left.
//
// The float kernel compares the disparities' bits as int32, which spreads
// the compares over all vector ALUs: for floats above 0 the bits order as
// the values do, every negative float (and -0) has negative bits, and a
// NaN's bits lie above +Inf's. Each interval below has a lower bound above
// 0 and a finite upper bound, so 'bits within [lo, hi]' is exactly 'd
// within [lo, hi]', and a floor match is a valid pixel.
__attribute__((target("avx2"))) int ClassifyUprightRowF32Avx2(const float* __restrict row, int n,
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
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[1]))) << 8 |
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[2])))
                             << 16 |
                         static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(f[3]))) << 24;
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
  if (u < n) ClassifyUprightRowF32Portable(row, u, n, p, slot, floor_col, counts);
  if (p.chunks == nullptr) return 0;
  AddKeptChunks(*p.chunks, kept_chunks, row);
  return n / 32 * 32;
}

// Bytes of x within [lo, hi], unsigned: x >= lo <=> max(x, lo) == x.
__attribute__((target("avx2"), always_inline)) inline __m256i InsideU8(__m256i x, __m256i lo,
                                                                       __m256i hi) {
  return _mm256_and_si256(_mm256_cmpeq_epi8(_mm256_max_epu8(x, lo), x),
                          _mm256_cmpeq_epi8(_mm256_min_epu8(x, hi), x));
}

__attribute__((target("avx2"))) int ClassifyUprightRowU8Avx2(const std::uint8_t* __restrict row,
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
  if (u < n) ClassifyUprightRowU8Portable(row, u, n, p, slot, floor_col, counts);
  if (p.chunks == nullptr) return 0;
  AddKeptChunks(*p.chunks, kept_chunks, row);
  return n / 32 * 32;
}

// The 32-pixel AVX2 form of ScatterChunk: AddSlot for each slot value.
template <typename T>
__attribute__((target("avx2"))) void ScatterChunk32(__m256i v, unsigned left,
                                                    const std::uint8_t* slot, const T* row,
                                                    int band, int offset, const CellSums& cells) {
  __m256i lanes[4];
  if constexpr (std::is_same_v<T, float>) {
    for (int j = 0; j < 4; ++j) {
      lanes[j] =
          _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(slot + 8 * j)));
    }
  }
  const std::size_t cell_row = static_cast<std::size_t>(band) * cells.levels;
  while (left != 0) {
    left &= ~AddSlot(slot[__builtin_ctz(left)], v, lanes, row, cell_row, offset, cells);
  }
}

template <typename T>
__attribute__((target("avx2"))) void ScatterUprightAvx2(const std::uint8_t* slot, const T* row,
                                                        int from, int bands, const int* band_begin,
                                                        std::uint8_t reject,
                                                        const CellSums& cells) {
  const __m256i rejected = _mm256_set1_epi8(static_cast<char>(reject));
  const __m256i lane = _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16,
                                        17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
  ScatterUprightWith(
      slot, row, from, bands, band_begin, reject, cells,
      [&](const std::uint8_t* s, const T* r, int band, int offset,
          int columns) __attribute__((target("avx2"))) {
        __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s));
        if (columns < 32) {
          // Lanes past the band's end are the next band's: rejected here,
          // and the chunk's slots read from this masked copy.
          alignas(32) std::uint8_t masked[32];
          v = _mm256_blendv_epi8(
              rejected, v, _mm256_cmpgt_epi8(_mm256_set1_epi8(static_cast<char>(columns)), lane));
          _mm256_store_si256(reinterpret_cast<__m256i*>(masked), v);
          const unsigned kept =
              ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, rejected)));
          if (kept != 0) ScatterChunk32(v, kept, masked, r, band, offset, cells);
          return;
        }
        const unsigned kept =
            ~static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(v, rejected)));
        if (kept != 0) ScatterChunk32(v, kept, s, r, band, offset, cells);
      });
}

}  // namespace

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
  return StepPixelsPortable(line, from, step, i, width, out) || close_calls != 0;
}

void AddKeptChunksAvx2(const ChunkWork& work, int count, const float* row) {
  AddKeptChunks(work, count, row);
}

void AddKeptChunksAvx2(const ChunkWork& work, int count, const std::uint8_t* row) {
  AddKeptChunks(work, count, row);
}

const RowKernels& Avx2Kernels() {
  static const RowKernels kernels{Kernels::kAvx2,
                                  ClassifyUprightRowF32Avx2,
                                  ClassifyUprightRowU8Avx2,
                                  ScatterUprightAvx2<float>,
                                  ScatterUprightAvx2<std::uint8_t>,
                                  nullptr,
                                  StepPixelsAvx2,
                                  true};
  return kernels;
}

}  // namespace xhmap::xh::internal

#endif  // XHMAP_XH_X86
