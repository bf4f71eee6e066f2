// SSE2 row kernels: classification is the portable loops', which the
// compiler vectorises with SSE2 anyway; the kept pixels are added 16 at a
// time. SSE2 is part of x86-64, so these need no target attribute. The
// AVX2 and AVX-512 kernels use them for the columns of a band past its
// last whole 32-pixel chunk.

#include "services/obstacle/xh/xh_stage_internal.h"

#if XHMAP_XH_X86
#include <emmintrin.h>

#include <type_traits>

namespace xhmap::xh::internal {
namespace {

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

}  // namespace

template <typename T>
void ScatterColumnsSse2(const std::uint8_t* slot, const T* row, int u, int u1, int band, int u0,
                        std::uint8_t reject, const CellSums& cells) {
  for (; u + 16 <= u1; u += 16) {
    unsigned kept = 0;
    const __m128i v = LoadSlots(slot + u, reject, kept);
    if (kept != 0) ScatterChunk(v, kept, slot + u, row + u, band, u - u0, cells);
  }
  ScatterColumnsPortable(slot, row, u, u1, band, u0, reject, cells);
}

template void ScatterColumnsSse2(const std::uint8_t*, const float*, int, int, int, int,
                                 std::uint8_t, const CellSums&);
template void ScatterColumnsSse2(const std::uint8_t*, const std::uint8_t*, int, int, int, int,
                                 std::uint8_t, const CellSums&);

const RowKernels& Sse2Kernels() {
  const RowKernels& portable = PortableKernels();
  static const RowKernels kernels{Kernels::kSse2,
                                  portable.classify_f32,
                                  portable.classify_u8,
                                  ScatterByBand<float, ScatterColumnsSse2<float>>,
                                  ScatterByBand<std::uint8_t, ScatterColumnsSse2<std::uint8_t>>,
                                  nullptr,
                                  portable.step_pixels,
                                  false};
  return kernels;
}

}  // namespace xhmap::xh::internal

#endif  // XHMAP_XH_X86
