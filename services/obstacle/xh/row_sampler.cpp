// The roll-compensation row sampler of XhStage (see RowSampler).

#include <cstring>

#include "services/obstacle/xh/xh_stage_internal.h"

#if XHMAP_XH_X86
#include <immintrin.h>
#endif

namespace xhmap::xh::internal {

bool StepPixelsPortable(const SampleLine& line, double from, double step, int k0, int width,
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

namespace {

constexpr int kPad = RowSampler::kPad;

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
long RoundHalfAway(double x) {
  const long t = static_cast<long>(x);
  const double f = x - static_cast<double>(t);
  return t + static_cast<long>(f >= 0.5) - static_cast<long>(f <= -0.5);
}

// out[0, width) of a frame 'width' columns wide whose row v starts at
// rows[v], segment by segment, moving the walk on; 'copy' moves kPad
// elements. The walk must live in the caller's locals: the copies may
// alias any memory, so state kept in memory would be reloaded after each.
template <typename T, typename Copy>
inline __attribute__((always_inline)) void CopyRow(const void* const* rows, int width, Walk& w,
                                                   T* out, Copy copy) {
  int u = 0;
  while (u < width) {
    // One run of a constant column offset. Its pixels whose source
    // column lies in the frame, [inner_begin, inner_end), copy whole
    // blocks per segment (every table row can be read kPad elements past
    // its end); the few others, at the frame's sides, go one by one.
    const int run_end = std::min(*w.next_offset, width);
    const long offset = w.offset;
    const int inner_begin = static_cast<int>(std::clamp<long>(-offset, u, run_end));
    const int inner_end = static_cast<int>(std::clamp<long>(width - offset, inner_begin, run_end));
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
inline __attribute__((always_inline)) void CopyBlock(T* dst, const T* src) {
  std::memcpy(dst, src, kPad * sizeof(T));
}

template <typename T>
void CopySegments(const void* const* rows, int width, Walk walk, T* out) {
  CopyRow(rows, width, walk, out, CopyBlock<T>);
}

#if XHMAP_XH_X86
// The same with 32-byte moves.
template <typename T>
__attribute__((target("avx2"))) void CopySegmentsAvx2(const void* const* rows, int width, Walk walk,
                                                      T* out) {
  CopyRow(
      rows, width, walk, out, [](T * dst, const T* src) __attribute__((target("avx2"))) {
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

}  // namespace

RowSampler::Margins RowSampler::TableMargins(const ImageRotation& r, int width, int rows) {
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

RowSampler::RowSampler(const ImageRotation& r, const cv::Mat& src, const Margins& margins,
                       const RowKernels& kernels, const Buffers& buffers)
    : r_(r),
      kernels_(&kernels),
      width_(src.cols),
      row_steps_(buffers.steps),
      offset_steps_(buffers.steps + src.cols + 8),
      rows_(buffers.row_table + margins.before) {
  for (int i = 0; i < margins.before; ++i) buffers.row_table[i] = buffers.zeros;
  for (int v = 0; v + 1 < src.rows; ++v) rows_[v] = src.ptr(v);
  if (src.rows > 0) {
    std::memcpy(buffers.last_row, src.ptr(src.rows - 1), src.cols * src.elemSize());
    rows_[src.rows - 1] = buffers.last_row;
  }
  for (int i = 0; i < margins.after; ++i) rows_[src.rows + i] = buffers.zeros;
}

void RowSampler::Sample(int v, float* out) const { SampleRow(v, out); }
void RowSampler::Sample(int v, std::uint8_t* out) const { SampleRow(v, out); }

template <typename T>
void RowSampler::SampleRow(int v, T* out) const {
  const double dv = v - r_.cy_px;
  // vs(u) = q - s u and offset(u) = lround(us(u)) - u = lround(p - (1 - c) u).
  const SampleLine rows(r_.cy_px + r_.sin_a * r_.cx_px + r_.cos_a * dv, r_.sin_a, width_);
  const SampleLine offsets(r_.cx_px - r_.cos_a * r_.cx_px + r_.sin_a * dv, 1.0 - r_.cos_a, width_);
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
  if (kernels_->wide_copies) return CopySegmentsAvx2(rows_, width_, w, out);
#endif
  CopySegments(rows_, width_, w, out);
}

long RowSampler::SourceRow(int u, int v) const {
  double us = 0.0, vs = 0.0;
  r_.Inverse(u, v, us, vs);
  return RoundHalfAway(vs);
}

long RowSampler::SourceColumn(int u, int v) const {
  double us = 0.0, vs = 0.0;
  r_.Inverse(u, v, us, vs);
  return RoundHalfAway(us) - u;
}

// The pixels in (0, width) where the line's value steps on from value(0) =
// 'first', ascending, into out; returns how many. The k-th step leaves
// first -/+ k at first -/+ (k + 1/2) (falling / rising).
int RowSampler::Steps(const SampleLine& line, long first, int v, bool is_row, int* out) const {
  if (line.slope == 0.0) return 0;
  const double step = line.slope > 0.0 ? -1.0 : 1.0;
  const double from = static_cast<double>(first) + 0.5 * step;
  const bool close_call = kernels_->step_pixels(line, from, step, width_, out);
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

}  // namespace xhmap::xh::internal
