#ifndef XHMAP_XH_XH_STAGE_INTERNAL_H_
#define XHMAP_XH_XH_STAGE_INTERNAL_H_

// What the files of XhStage share: the row kernels' parameters, one table
// of row kernels per instruction set (xh_kernels_*.cpp, chosen in
// xh_kernels.cpp) and the roll-compensation row sampler. Only those files
// include this header.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

#include "services/obstacle/xh/roll_compensation.h"
#include "services/obstacle/xh/xh_stage.h"

// On x86-64 with GCC or Clang the SSE2, AVX2 and AVX-512 kernels are
// compiled (each function for its own instruction set) and picked at run
// time; elsewhere only the portable loops, which the compiler vectorises.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define XHMAP_XH_X86 1
#else
#define XHMAP_XH_X86 0
#endif

namespace xhmap::xh::internal {

constexpr float kFloatMax = std::numeric_limits<float>::max();
constexpr float kFloatInf = std::numeric_limits<float>::infinity();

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

// When no 32-column chunk spans two bands, the AVX2 and AVX-512 kernels do
// a chunk's whole work: floor pixels counted per chunk (chunk u / 32)
// while the masks are in registers, and the kept pixels added to the cells
// in a second pass over the chunks that have any. Other layouts, the
// portable and SSE2 kernels and row tails count floor pixels per column
// and leave the kept pixels to the scatter kernel.
struct ChunkWork {
  std::uint32_t* floor = nullptr;         // floor pixels per chunk
  const std::uint8_t* band = nullptr;     // band of each chunk
  const std::uint16_t* offset = nullptr;  // its first column minus the band's
  KeptChunk* kept = nullptr;              // room for every chunk of a row
  const CellSums* cells = nullptr;
};

// One row's intervals for float input: floor, kept (metric band within the
// range) and the XH-map range, with the bins of the range.
struct UprightRowF32 {
  float floor_lo, floor_hi;
  float keep_lo, keep_hi;
  float range_lo, range_hi;
  float inv_bin_width;
  int last_bin;
  int reject;
  const ChunkWork* chunks = nullptr;  // see ChunkWork
};

// The same for 8-bit input: one level per integer disparity of the range.
struct UprightRowU8 {
  std::uint8_t floor_lo, floor_hi;
  std::uint8_t keep_lo, keep_hi;
  std::uint8_t range_lo, range_hi;
  std::uint8_t reject;
  const ChunkWork* chunks = nullptr;  // see ChunkWork
};

// Classification of columns [u0, n) of one upright row: slot[u] is the
// pixel's level when it is kept, 'reject' otherwise; floor pixels add 1 to
// floor_col[u]. Every other kernel must agree with these; they also finish
// the rows the vector kernels leave a tail of.
void ClassifyUprightRowF32Portable(const float* __restrict row, int u0, int n,
                                   const UprightRowF32& p, std::uint8_t* __restrict slot,
                                   std::uint16_t* __restrict floor_col, RowCounts& counts);
void ClassifyUprightRowU8Portable(const std::uint8_t* __restrict row, int u0, int n,
                                  const UprightRowU8& p, std::uint8_t* __restrict slot,
                                  std::uint16_t* __restrict floor_col, RowCounts& counts);

#if XHMAP_XH_X86
// The second pass of the chunk path (ChunkWork): the kept pixels of the
// 'count' chunks listed in work.kept added to the cells, with AVX2 (the
// AVX-512 classifiers list their chunks the same way).
void AddKeptChunksAvx2(const ChunkWork& work, int count, const float* row);
void AddKeptChunksAvx2(const ChunkWork& work, int count, const std::uint8_t* row);
#endif

// Adds the kept pixels of columns [u, u1) of 'band', whose first column is
// u0, to the cells: one by one (portable), or 16 at a time and the rest one
// by one (SSE2; also the tail of the wider kernels' bands).
template <typename T>
void ScatterColumnsPortable(const std::uint8_t* slot, const T* row, int u, int u1, int band, int u0,
                            std::uint8_t reject, const CellSums& cells);
#if XHMAP_XH_X86
template <typename T>
void ScatterColumnsSse2(const std::uint8_t* slot, const T* row, int u, int u1, int band, int u0,
                        std::uint8_t reject, const CellSums& cells);
#endif

// A scatter kernel that hands the columns of each band from 'from' on to
// Columns (a ScatterColumns* above).
template <typename T, void (*Columns)(const std::uint8_t*, const T*, int, int, int, int,
                                      std::uint8_t, const CellSums&)>
void ScatterByBand(const std::uint8_t* slot, const T* row, int from, int bands,
                   const int* band_begin, std::uint8_t reject, const CellSums& cells) {
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    if (u1 > from) Columns(slot, row, std::max(u0, from), u1, band, u0, reject, cells);
  }
}

#if XHMAP_XH_X86
// The band loop of the AVX2 and AVX-512 scatter kernels: 'chunk32'(slot,
// row, band, offset, columns) adds the kept pixels of the first 'columns'
// (at most 32) of 32 columns from 'offset' in 'band' on. The rest of a
// band, narrower than 32 columns (bands of 15 columns on a 1226-column
// KITTI frame, say), is one masked chunk too where 32 columns from it are
// still in the row; at the row's end it goes to ScatterColumnsSse2.
// Inlined into each kernel, so that 'chunk32' is compiled for its
// instruction set.
template <typename T, typename Chunk32>
inline __attribute__((always_inline)) void ScatterUprightWith(
    const std::uint8_t* slot, const T* row, int from, int bands, const int* band_begin,
    std::uint8_t reject, const CellSums& cells, Chunk32 chunk32) {
  const int width = band_begin[bands];
  for (int band = 0; band < bands; ++band) {
    const int u0 = band_begin[band];
    const int u1 = band_begin[band + 1];
    if (u1 <= from) continue;
    int u = std::max(u0, from);
    for (; u + 32 <= u1; u += 32) chunk32(slot + u, row + u, band, u - u0, 32);
    if (u < u1) {
      if (u + 32 <= width) {
        chunk32(slot + u, row + u, band, u - u0, u1 - u);
      } else {
        ScatterColumnsSse2(slot, row, u, u1, band, u0, reject, cells);
      }
    }
  }
}
#endif

// value(u) = lround(base - slope u) along one compensated row (see
// RowSampler).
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

// out[k] = floor(x_k) + 1 for k in [k0, line.max_steps), the first pixel
// past the k-th step of a line at x_k = (base - (from + step k)) / slope,
// clamped to [-1, width + 1]; returns whether some x_k below 'width' lies
// within the line's tolerance of a pixel.
bool StepPixelsPortable(const SampleLine& line, double from, double step, int k0, int width,
                        int* out);
#if XHMAP_XH_X86
bool StepPixelsAvx2(const SampleLine& line, double from, double step, int width, int* out);
#endif

// One instruction set's row kernels.
struct RowKernels {
  Kernels kernels;
  // Classifies one row of n pixels; returns the first column whose kept
  // pixels are still to be scattered (0 unless the kernel added them).
  int (*classify_f32)(const float* row, int n, const UprightRowF32& p, std::uint8_t* slot,
                      std::uint16_t* floor_col, RowCounts& counts);
  int (*classify_u8)(const std::uint8_t* row, int n, const UprightRowU8& p, std::uint8_t* slot,
                     std::uint16_t* floor_col, RowCounts& counts);
  // Adds the kept pixels of one classified row from column 'from' on.
  void (*scatter_f32)(const std::uint8_t* slot, const float* row, int from, int bands,
                      const int* band_begin, std::uint8_t reject, const CellSums& cells);
  void (*scatter_u8)(const std::uint8_t* slot, const std::uint8_t* row, int from, int bands,
                     const int* band_begin, std::uint8_t reject, const CellSums& cells);
  // Moves CellSums::lanes into the cells' counts and offsets after a
  // frame, zeroing them; null for kernels that keep no lane counts.
  void (*fold_lanes)(std::uint16_t* lanes, std::size_t cells, std::uint32_t* count,
                     std::uint64_t* offset);
  // StepPixels* from k0 = 0.
  bool (*step_pixels)(const SampleLine& line, double from, double step, int width, int* out);
  bool wide_copies;  // the row sampler copies with 32-byte moves (AVX2)
};

const RowKernels& PortableKernels();
#if XHMAP_XH_X86
const RowKernels& Sse2Kernels();
const RowKernels& Avx2Kernels();
const RowKernels& Avx512Kernels();
#endif

// The table of the set ResolveKernels(requested) gives.
const RowKernels& KernelTable(Kernels requested);

// Nearest-neighbour roll compensation one compensated row at a time, as
// CompensateRoll does it: pixel (u, v) takes the source pixel at
// (lround(us), lround(vs)) of ImageRotation::Inverse. Along a row both are
// linear in u, us = P + c u and vs = Q - s u, so the row is a chain of
// segments of consecutive source pixels: a segment ends where the source
// row lround(vs) steps or the column offset lround(us) - u does. Both step
// along arithmetic progressions, computed per row; a step that falls
// within rounding error of a pixel is settled with the exact formula.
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
  static Margins TableMargins(const ImageRotation& r, int width, int rows);

  // Memory the sampler works in, kept by its owner between frames.
  // 'steps' has room for 2 (width + 8) ints; 'row_table' for rows plus the
  // margins' pointers; 'zeros' holds width + kPad zero elements and
  // 'last_row' room for as many.
  struct Buffers {
    int* steps;
    const void** row_table;
    const void* zeros;
    void* last_row;
  };

  // Fills the row table: the start of each source row, and 'zeros' for rows
  // outside the frame. The frame's last row, which may end where the
  // frame's memory does, is copied to 'last_row': every row in the table
  // can be read kPad elements past its end.
  RowSampler(const ImageRotation& r, const cv::Mat& src, const Margins& margins,
             const RowKernels& kernels, const Buffers& buffers);

  // Fills out[0, width) with compensated row v; 'out' has kPad spare
  // elements after width. The overload matches the frame's type.
  void Sample(int v, float* out) const;
  void Sample(int v, std::uint8_t* out) const;

 private:
  template <typename T>
  void SampleRow(int v, T* out) const;
  long SourceRow(int u, int v) const;
  long SourceColumn(int u, int v) const;
  int Steps(const SampleLine& line, long first, int v, bool is_row, int* out) const;

  ImageRotation r_;
  const RowKernels* kernels_;
  int width_;
  int* row_steps_;
  int* offset_steps_;
  const void** rows_;  // row v of the frame at rows_[v], zeros around
};

}  // namespace xhmap::xh::internal

#endif  // XHMAP_XH_XH_STAGE_INTERNAL_H_
