// AVX-512 (F, BW, VL, DQ) row kernels: compares give lane masks that chain
// into the next compare, and counts are popcounts of the masks. Each
// function is compiled for AVX-512 by its target attribute; the stage runs
// these only where the CPU has AVX-512 and AVX2 (the row sampler's steps
// and copies and the chunk path's second pass are the AVX2 ones).

#include "services/obstacle/xh/xh_stage_internal.h"

#if XHMAP_XH_X86
#include <immintrin.h>

#include <type_traits>

#define XHMAP_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx512dq")))

// GCC 12 warns about its own AVX-512 intrinsics (GCC bug 105593); clang
// has no such warning.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace xhmap::xh::internal {
namespace {

// Lists the chunk of 32 pixels from column u for the chunk path's second
// pass (AddKeptChunksAvx2) when it keeps any pixel, and adds its floor
// pixels to the chunk's count; as the AVX2 kernels' ListChunk, without a
// branch.
XHMAP_AVX512 inline void ListChunk(const ChunkWork& work, int u, const __m128i* slots,
                                   __mmask32 kept, __mmask32 floor, int& count) {
  const int c = u >> 5;
  work.floor[c] += static_cast<std::uint32_t>(__builtin_popcount(floor));
  KeptChunk& entry = work.kept[count];
  _mm_store_si128(reinterpret_cast<__m128i*>(entry.slots), slots[0]);
  _mm_store_si128(reinterpret_cast<__m128i*>(entry.slots + 16), slots[1]);
  entry.mask = kept;
  entry.chunk = c;
  count += kept != 0;
}

XHMAP_AVX512 int ClassifyUprightRowF32Avx512(const float* __restrict row, int n,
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
  int kept_chunks = 0;
  for (; u + 32 <= n; u += 32) {
    __mmask16 floor[2];
    __mmask16 kept[2];
    __m128i bytes[2];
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
      bytes[j] = _mm512_cvtepi32_epi8(_mm512_mask_blend_epi32(keep, reject, bin));
      valid_count += __builtin_popcount(valid);
      in_range_count += __builtin_popcount(in_range);
      floor[j] = f;
      kept[j] = keep;
    }
    const __mmask32 f32 =
        static_cast<__mmask32>(floor[0]) | (static_cast<__mmask32>(floor[1]) << 16);
    if (p.chunks != nullptr) {
      ListChunk(*p.chunks, u, bytes,
                static_cast<__mmask32>(kept[0]) | static_cast<__mmask32>(kept[1]) << 16, f32,
                kept_chunks);
      continue;
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(slot + u), bytes[0]);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(slot + u + 16), bytes[1]);
    __m512i* c = reinterpret_cast<__m512i*>(floor_col + u);
    const __m512i columns = _mm512_loadu_si512(c);
    _mm512_storeu_si512(c, _mm512_mask_add_epi16(columns, f32, columns, one));
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
  if (u < n) ClassifyUprightRowF32Portable(row, u, n, p, slot, floor_col, counts);
  if (p.chunks == nullptr) return 0;
  AddKeptChunksAvx2(*p.chunks, kept_chunks, row);
  return n / 32 * 32;
}

XHMAP_AVX512 int ClassifyUprightRowU8Avx512(const std::uint8_t* __restrict row, int n,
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
  int kept_chunks = 0;
  for (; u + 64 <= n; u += 64) {
    const __m512i d = _mm512_loadu_si512(row + u);
    // Bounds are >= 1, so 0 (no match) is never floor, in range or kept;
    // keep bounds lie inside the range.
    const __mmask64 floor = _mm512_mask_cmple_epu8_mask(_mm512_cmpge_epu8_mask(d, flo), d, fhi);
    const __mmask64 in_range = _mm512_mask_cmple_epu8_mask(
        _mm512_mask_cmpge_epu8_mask(static_cast<__mmask64>(~floor), d, rlo), d, rhi);
    const __mmask64 keep =
        _mm512_mask_cmple_epu8_mask(_mm512_mask_cmpge_epu8_mask(in_range, d, klo), d, khi);
    const __m512i s = _mm512_mask_blend_epi8(keep, reject, _mm512_sub_epi8(d, rlo));
    valid_count += __builtin_popcountll(_mm512_cmpneq_epu8_mask(d, zero));
    in_range_count += __builtin_popcountll(in_range);
    if (p.chunks != nullptr) {
      // The two chunks of the 64 pixels (the lane indices must be constants).
      const __m128i first[2] = {_mm512_extracti32x4_epi32(s, 0), _mm512_extracti32x4_epi32(s, 1)};
      const __m128i second[2] = {_mm512_extracti32x4_epi32(s, 2), _mm512_extracti32x4_epi32(s, 3)};
      ListChunk(*p.chunks, u, first, static_cast<__mmask32>(keep), static_cast<__mmask32>(floor),
                kept_chunks);
      ListChunk(*p.chunks, u + 32, second, static_cast<__mmask32>(keep >> 32),
                static_cast<__mmask32>(floor >> 32), kept_chunks);
      continue;
    }
    _mm512_storeu_si512(slot + u, s);
    __m512i* c0 = reinterpret_cast<__m512i*>(floor_col + u);
    __m512i* c1 = reinterpret_cast<__m512i*>(floor_col + u + 32);
    const __m512i a = _mm512_loadu_si512(c0);
    const __m512i b = _mm512_loadu_si512(c1);
    _mm512_storeu_si512(c0, _mm512_mask_add_epi16(a, static_cast<__mmask32>(floor), a, one));
    _mm512_storeu_si512(c1, _mm512_mask_add_epi16(b, static_cast<__mmask32>(floor >> 32), b, one));
  }
  counts.valid += valid_count;
  counts.in_range += in_range_count;
  if (u < n) {
    // A whole 32-pixel chunk left: the chunk path takes it, as the AVX2
    // kernel would; the rest goes to the portable loop.
    const int whole = p.chunks != nullptr ? n / 32 * 32 : u;
    if (whole > u) {
      const __m256i d = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + u));
      const __mmask32 floor = _mm256_mask_cmple_epu8_mask(
          _mm256_cmpge_epu8_mask(d, _mm512_castsi512_si256(flo)), d, _mm512_castsi512_si256(fhi));
      const __mmask32 in_range =
          _mm256_mask_cmple_epu8_mask(_mm256_mask_cmpge_epu8_mask(static_cast<__mmask32>(~floor), d,
                                                                  _mm512_castsi512_si256(rlo)),
                                      d, _mm512_castsi512_si256(rhi));
      const __mmask32 keep = _mm256_mask_cmple_epu8_mask(
          _mm256_mask_cmpge_epu8_mask(in_range, d, _mm512_castsi512_si256(klo)), d,
          _mm512_castsi512_si256(khi));
      const __m256i s = _mm256_mask_blend_epi8(keep, _mm512_castsi512_si256(reject),
                                               _mm256_sub_epi8(d, _mm512_castsi512_si256(rlo)));
      counts.valid += __builtin_popcount(_mm256_cmpneq_epu8_mask(d, _mm256_setzero_si256()));
      counts.in_range += __builtin_popcount(in_range);
      const __m128i half[2] = {_mm256_castsi256_si128(s), _mm256_extracti128_si256(s, 1)};
      ListChunk(*p.chunks, u, half, keep, floor, kept_chunks);
      u = whole;
    }
    if (u < n) ClassifyUprightRowU8Portable(row, u, n, p, slot, floor_col, counts);
  }
  if (p.chunks == nullptr) return 0;
  AddKeptChunksAvx2(*p.chunks, kept_chunks, row);
  return n / 32 * 32;
}

// The AVX2 kernels' ScatterChunk32 with mask registers: a compare gives the lanes of one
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
XHMAP_AVX512 void ScatterUprightAvx512(const std::uint8_t* slot, const T* row, int from, int bands,
                                       const int* band_begin, std::uint8_t reject,
                                       const CellSums& cells) {
  const __m256i rejected = _mm256_set1_epi8(static_cast<char>(reject));
  ScatterUprightWith(
      slot, row, from, bands, band_begin, reject, cells,
      [&](const std::uint8_t* s, const T* r, int band, int offset, int columns) XHMAP_AVX512 {
        // Lanes past a narrow band's end are the next band's: masked off.
        // ScatterChunk32Avx512 reads slots only at kept lanes and sums
        // with masked loads, so it can read them from 's' itself.
        const __mmask32 in_band = columns < 32 ? (__mmask32{1} << columns) - 1 : ~__mmask32{0};
        const __m256i v = _mm256_mask_blend_epi8(
            in_band, rejected, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s)));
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

}  // namespace

const RowKernels& Avx512Kernels() {
  static const RowKernels kernels{Kernels::kAvx512,
                                  ClassifyUprightRowF32Avx512,
                                  ClassifyUprightRowU8Avx512,
                                  ScatterUprightAvx512<float>,
                                  ScatterUprightAvx512<std::uint8_t>,
                                  FoldLaneCounts,
                                  StepPixelsAvx2,
                                  true};
  return kernels;
}

}  // namespace xhmap::xh::internal

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif  // XHMAP_XH_X86
