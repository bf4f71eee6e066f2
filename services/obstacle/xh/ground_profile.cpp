#include "services/obstacle/xh/ground_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace xhmap::xh {
namespace {

constexpr int kSlopeBins = 41;        // candidate slopes of a segment
constexpr double kVoteMargin = 1.15;  // votes reach this far past the slope limit
constexpr int kMaxSegments = 400;     // a bound on depth range / knot spacing
constexpr double kMinDepthStepM = 1e-3;
constexpr double kSlopeChangeStd = 0.05;     // prior std of a segment's slope about the last one's
constexpr int kMinNoiseSamples = 50;         // floor residuals needed to measure the noise
constexpr std::size_t kNoiseSamples = 2048;  // floor residuals the noise is measured on, at most
constexpr int kNoiseSegments = 4;            // nearest segments they come from
constexpr double kMadToStd = 1.4826;
constexpr double kMinNoisePx = 0.02;
constexpr double kMaxNoisePx = 3.0;
constexpr double kNoiseWindowMarginPx = 1.0;         // residuals within sigmas * noise + this count
constexpr double kByteQuantisationVar = 1.0 / 12.0;  // [px^2] of integer disparities
constexpr double kGrazingRows = 0.25;                // rows a knot at least rises over the last one
constexpr double kExtendMinFraction = 0.25;  // of the least disparity: where the band's rows end
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kChunk = 32;  // sampled positions of a row Collect reads together
// Samples of one row with the same disparity key are one sample of their
// count: an 8-bit disparity is its own key (exact); a float one is rounded
// down to 1/kFloatKeysPerPx px, the step of OpenCV's block matchers (their
// fixed-point output has 4 fractional bits), and the first sample of a key
// stands for the others.
constexpr int kRowKeys = 256;  // a power of two
constexpr double kFloatKeysPerPx = 16.0;
constexpr double kMaxKeyedPx = 1e8;  // keeps a key an int

GroundProfileOptions Validated(const GroundProfileOptions& o) {
  ValidateGroundProfileOptions(o);
  return o;
}

}  // namespace

void ValidateGroundProfileOptions(const GroundProfileOptions& o) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("ground profile: " + what);
  };
  require(std::isfinite(o.slope_limit_rad) && o.slope_limit_rad >= 0.0 && o.slope_limit_rad <= 0.7,
          "slope_limit_rad must be in [0, 0.7] (40 deg)");
  require(std::isfinite(o.knot_spacing_m) && o.knot_spacing_m >= 0.05 && o.knot_spacing_m <= 10.0,
          "knot_spacing_m must be in [0.05, 10]");
  require(o.column_step >= 1 && o.column_step <= 64, "column_step must be in [1, 64]");
  require(o.row_step >= 1 && o.row_step <= 16, "row_step must be in [1, 16]");
  require(o.rows_per_segment >= 1 && o.rows_per_segment <= 1000,
          "rows_per_segment must be in [1, 1000]");
  require(std::isfinite(o.noise_sigmas) && o.noise_sigmas >= 0.5 && o.noise_sigmas <= 10.0,
          "noise_sigmas must be in [0.5, 10]");
  require(std::isfinite(o.min_spread_px) && o.min_spread_px >= 0.0, "min_spread_px must be >= 0");
  require(std::isfinite(o.max_spread_px) && o.max_spread_px >= o.min_spread_px,
          "max_spread_px must be >= min_spread_px");
  require(std::isfinite(o.initial_noise_px) && o.initial_noise_px >= kMinNoisePx &&
              o.initial_noise_px <= kMaxNoisePx,
          "initial_noise_px must be in [0.02, 3]");
  require(std::isfinite(o.min_support_fraction) && o.min_support_fraction >= 0.0 &&
              o.min_support_fraction <= 1.0,
          "min_support_fraction must be in [0, 1]");
  require(o.min_support_pixels >= 1, "min_support_pixels must be at least 1");
  require(std::isfinite(o.max_height_m) && o.max_height_m > 0.0, "max_height_m must be > 0");
}

GroundProfileEstimator::GroundProfileEstimator(const GroundProfileOptions& options)
    : options_(Validated(options)), noise_px_(options.initial_noise_px) {
  slope_votes_.resize(kSlopeBins + 1);
  byte_values_.resize(256);
  row_keys_.resize(kRowKeys);
  stats_.knot_depth_m.reserve(kMaxSegments + 2);  // and the knot a profile seen to the end gets
  stats_.knot_height_m.reserve(kMaxSegments + 2);
}

template <typename T>
void GroundProfileEstimator::Collect(const cv::Mat& disparity, const GroundFrame& frame,
                                     double depth0, double bc, double reach, int segments) {
  const double fb = frame.geometry.focal_px * frame.geometry.baseline_m;
  const double inv_spacing = 1.0 / options_.knot_spacing_m;
  const double noise = disparity.type() == CV_8UC1
                           ? std::sqrt(noise_px_ * noise_px_ + kByteQuantisationVar)
                           : noise_px_;
  const double tolerance_scale = options_.noise_sigmas * noise;
  // tolerance = scale (h + tan(limit) Z) / d, with Z = f B / d.
  const double tolerance_h = tolerance_scale * frame.band.increment_rows_per_px * bc;
  const double tolerance_z = tolerance_scale * std::tan(options_.slope_limit_rad) * fb;
  const double min_d = frame.min_disparity_px;
  const double max_height = options_.max_height_m;
  const FloorBand& band = frame.band;
  const int first = std::max(0, frame.first_row);
  const double half = 0.5;
  const int rows = disparity.rows, cols = disparity.cols, column_step = options_.column_step;
  // Near rows see little depth each: sample them at most rows_per_segment
  // times a segment (the calibrated floor's rows per metre are
  // increment f B / Z^2), far rows every row_step.
  const double rows_per_metre_scale = band.increment_rows_per_px * fb;
  // Each sample is written in place (a sample built aside and copied in is
  // stored field by field and loaded whole, which stalls the store
  // forwarding). Estimate sized collected_ to the most positions a frame has.
  Sample* const out = collected_.data();
  std::size_t n = 0;
  int* const count = segment_begin_.data() + 1;
  // What a sample takes from its disparity alone; false where the disparity
  // gives none (no match, NaN, nearer than the first knot, beyond the last).
  auto values_of = [&](double d, DisparityValues& r) {
    if (!(d >= min_d)) return false;  // also no match and NaN
    r.inv_d = 1.0 / d;                // +Inf gives depth 0, below depth0
    const double depth = fb * r.inv_d;
    if (!(depth >= depth0)) return false;
    const double along = (depth - depth0) * inv_spacing;
    r.segment = static_cast<int>(along);
    if (r.segment >= segments) return false;
    r.increment_d = band.increment_rows_per_px * d;
    const double dz = std::max(kMinDepthStepM, (along - r.segment) * options_.knot_spacing_m);
    r.dz = static_cast<float>(dz);
    r.inv_dz = 1.0f / r.dz;
    r.tolerance_m = static_cast<float>((tolerance_h + tolerance_z * r.inv_d) * r.inv_d);
    // Every knot is within the slope limits of the one before, from H = 0
    // at depth0, and a segment's votes reach kVoteMargin past the limits: a
    // sample farther from H = 0 than this is no segment's inlier and casts
    // no vote (a box, a wall, the sky), so it is not collected.
    r.height_bound = std::min(max_height, reach * (depth - depth0) + 2.0 * r.tolerance_m);
    return true;
  };
  // 8-bit disparities take them from a table of this frame's 256 values
  // (two divisions a sample fewer).
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    for (int value = 0; value < 256; ++value) {
      DisparityValues& r = byte_values_[value];
      if (!values_of(value, r)) r.segment = -1;
    }
  }
  int step = options_.row_step;
  RowKey* const keys = row_keys_.data();
  for (RowKey& k : row_keys_) k.stamp = -1;
  for (int v = disparity.rows - 1; v >= first; v -= step) {
    const int stamp = v;  // each row is visited once
    const double floor_d = FloorDisparityAtRow(band, v);
    step = options_.row_step;
    if (floor_d > min_d) {
      const double z = fb / floor_d;
      const double rows_in_segment = rows_per_metre_scale / (z * z) * options_.knot_spacing_m;
      step = std::max(step, static_cast<int>(rows_in_segment / options_.rows_per_segment));
    }
    // The row's floor line, FloorRow(d) = base_d + increment d.
    const double base_d =
        band.base_row_px - band.increment_rows_per_px * band.reference_disparity_px - v;
    // The row's disparities are read a chunk at a time before they are
    // used: the loads (each of another cache line) then do not wait for the
    // tests of the samples before them.
    for (int u0 = column_step / 2; u0 < cols; u0 += kChunk * column_step) {
      T values[kChunk];
      int m = 0;
      for (int u = u0; u < cols && m < kChunk; u += column_step) {
        int su = u, sv = v;
        bool inside = true;
        if (frame.rotate) {
          double fu, fv;
          frame.rotation.Inverse(u, v, fu, fv);
          // Nearest pixel, as the XH stage samples; truncation is floor here.
          inside = fu >= -half && fv >= -half;
          if (inside) {
            su = static_cast<int>(fu + half);
            sv = static_cast<int>(fv + half);
            inside = su < cols && sv < rows;
          }
        }
        // Outside the image: 0, no match.
        values[m++] = inside ? disparity.ptr<T>(sv)[su] : T{0};
      }
      for (int i = 0; i < m; ++i) {
        const T value = values[i];
        const double d = static_cast<double>(value);
        int key;
        if constexpr (std::is_same_v<T, std::uint8_t>) {
          key = value;
        } else {
          if (!(d >= min_d)) continue;  // also no match and NaN
          key = static_cast<int>(std::min(d, kMaxKeyedPx) * kFloatKeysPerPx);
        }
        RowKey& k = keys[key & (kRowKeys - 1)];
        if (k.stamp == stamp && k.key == key) {
          if (k.sample >= 0) ++out[k.sample].weight;
          continue;
        }
        k.stamp = stamp;
        k.key = key;
        k.sample = -1;
        DisparityValues computed;
        const DisparityValues* r = &computed;
        if constexpr (std::is_same_v<T, std::uint8_t>) {
          r = &byte_values_[value];
          if (r->segment < 0) continue;
        } else {
          if (!values_of(d, computed)) continue;
        }
        const double height = (base_d + r->increment_d) * bc * r->inv_d;
        if (std::abs(height) > r->height_bound) continue;
        k.sample = static_cast<int>(n);
        Sample& s = out[n++];
        s.v = static_cast<float>(v);
        s.d = static_cast<float>(d);
        s.dz = r->dz;
        s.inv_dz = r->inv_dz;
        s.height_m = static_cast<float>(height);
        s.tolerance_m = r->tolerance_m;
        s.segment = r->segment;
        s.weight = 1;
        // The sample's place in its segment, so that Bucket's moves do not
        // wait on one another's counter.
        s.rank = count[r->segment]++;
      }
    }
  }
  collected_count_ = n;
}

void GroundProfileEstimator::Bucket(int segments) {
  // Collect counted each segment's samples into begin[segment + 1].
  for (int k = 1; k <= segments; ++k) segment_begin_[k] += segment_begin_[k - 1];
  sorted_.resize(collected_count_);
  const int* const begin = segment_begin_.data();
  Sample* const sorted = sorted_.data();
  for (std::size_t i = 0; i < collected_count_; ++i) {
    const Sample& s = collected_[i];
    sorted[begin[s.segment] + s.rank] = s;
  }
}

bool GroundProfileEstimator::FitSegment(int segment, double h0, double tan_up, double tan_down,
                                        double offset_lo, double offset_hi, double previous_slope,
                                        double& slope, double& offset, int& inliers) {
  const Sample* const begin = sorted_.data() + segment_begin_[segment];
  const Sample* const end = sorted_.data() + segment_begin_[segment + 1];
  struct Range {
    const Sample* b;
    const Sample* e;
    const Sample* begin() const { return b; }
    const Sample* end() const { return e; }
  } samples{begin, end};
  inliers = 0;
  if (begin == end) return false;
  // Each sample votes for the slopes whose line from (z0, h0) passes
  // within its tolerance of it; a difference array makes each vote O(1).
  std::vector<int>& votes = slope_votes_;
  std::fill(votes.begin(), votes.end(), 0);
  // Votes reach a little past the limits, so that a slope at the limit
  // is not pulled inside by the noise of the points beyond it; the fitted
  // slope is clamped to the limits.
  const double vote_up = tan_up * kVoteMargin, vote_down = tan_down * kVoteMargin;
  const double span = vote_up + vote_down;
  const double bin_width = span > 0.0 ? span / (kSlopeBins - 1) : 1.0;
  // In bin units from the lowest slope, clamped to [-1, kSlopeBins] so
  // the conversions to int stay defined; bins [lo, hi] get the vote.
  const float inv_width = static_cast<float>(1.0 / bin_width);
  const float h0f = static_cast<float>(h0);
  const float shift = static_cast<float>(vote_down / bin_width);
  const float top = static_cast<float>(kSlopeBins);
  for (const Sample& s : samples) {
    const float centre = (s.height_m - h0f) * s.inv_dz * inv_width + shift;
    const float half = s.tolerance_m * s.inv_dz * inv_width;
    // ceil(x) for the low end, floor for the high, on clamped values.
    const float lo_f = std::min(std::max(centre - half, -1.0f), top);
    const float hi_f = std::min(std::max(centre + half, -1.0f), top);
    int lo = static_cast<int>(lo_f + 1.0f) - 1;        // floor, for lo_f >= -1
    if (static_cast<float>(lo) < lo_f) ++lo;           // ceil
    const int hi = static_cast<int>(hi_f + 1.0f) - 1;  // floor
    if (hi < 0 || lo > kSlopeBins - 1 || lo > hi) continue;
    votes[std::max(lo, 0)] += s.weight;
    votes[std::min(hi, kSlopeBins - 1) + 1] -= s.weight;
  }
  // The most voted slope; of a run of equally voted bins, its middle (a
  // few samples at one depth vote for a wide run centred on their slope).
  int best_first = -1, best_last = -1, best_votes = 0, running = 0;
  bool in_run = false;
  for (int b = 0; b < kSlopeBins; ++b) {
    running += votes[b];
    if (running > best_votes) {
      best_votes = running;
      best_first = best_last = b;
      in_run = true;
    } else if (running == best_votes && in_run) {
      best_last = b;
    } else {
      in_run = false;
    }
  }
  if (best_first < 0) return false;
  const double best = 0.5 * (best_first + best_last);
  slope = span > 0.0 ? -vote_down + best * bin_width : 0.0;
  // Least squares of height and slope on the inliers of the voted slope,
  // each weighted by its noise (its tolerance is noise_sigmas of its
  // height's std): the slope kept within the limit, the start height within
  // the inliers' mean tolerance of the knot (a kink inside the last segment
  // leaves its end a little off the ground).
  double count = 0.0, stol = 0.0;
  double w = 0.0, sz = 0.0, sh = 0.0, szz = 0.0, szh = 0.0;
  for (const Sample& s : samples) {
    const double dz = s.dz;
    const double dh = s.height_m - h0;
    if (std::abs(dh - slope * dz) <= s.tolerance_m) {
      const double pixels = s.weight;
      const double weight = pixels / (static_cast<double>(s.tolerance_m) * s.tolerance_m);
      count += pixels;
      stol += pixels * s.tolerance_m;
      w += weight;
      sz += weight * dz;
      sh += weight * dh;
      szz += weight * dz * dz;
      szh += weight * dz * dh;
    }
  }
  offset = 0.0;
  if (count >= 2.0 && offset_lo <= offset_hi) {
    // A prior pulls the slope to the last segment's: the ground's slope
    // changes by about kSlopeChangeStd from one segment to the next. In the
    // tolerance's units (weights of 1 / tolerance^2) its weight is
    // 1 / (noise_sigmas kSlopeChangeStd)^2. A segment of many precise
    // samples spread over its depth goes where they are; one seen in a few
    // noisy far rows stays close to the ground before it.
    const double prior =
        1.0 / (options_.noise_sigmas * options_.noise_sigmas * kSlopeChangeStd * kSlopeChangeStd);
    const double spread = szz - sz * sz / w;  // weighted sum of (dz - mean)^2
    slope = (szh - sz * sh / w + prior * previous_slope) / (spread + prior);
    slope = std::clamp(slope, -tan_down, tan_up);
    const double free_offset = (sh - slope * sz) / w;
    const double mean_tolerance = stol / count;
    offset = std::clamp(free_offset, std::max(offset_lo, -mean_tolerance),
                        std::min(offset_hi, mean_tolerance));
    // A clamped start height: the slope again, through it.
    if (offset != free_offset) {
      slope = std::clamp((szh - offset * sz + prior * previous_slope) / (szz + prior), -tan_down,
                         tan_up);
    }
  }
  const float base = static_cast<float>(h0 + offset);
  const float fslope = static_cast<float>(slope);
  int on_line = 0;  // a local: 'inliers' might alias the samples
  for (const Sample& s : samples) {
    on_line += std::abs(s.height_m - base - fslope * s.dz) <= s.tolerance_m ? s.weight : 0;
  }
  inliers = on_line;
  return true;
}

const GroundProfileStats& GroundProfileEstimator::Estimate(const cv::Mat& disparity,
                                                           const GroundFrame& frame,
                                                           FloorRows& rows) {
  if (disparity.type() != CV_32FC1 && disparity.type() != CV_8UC1) {
    throw std::invalid_argument("ground profile: disparity must be CV_32FC1 or CV_8UC1");
  }
  if (!IsValid(frame.geometry) || !(frame.min_disparity_px > 0.0)) {
    throw std::invalid_argument("ground profile: unusable geometry or minimum disparity");
  }
  if (!(std::isfinite(frame.band.base_row_px) && std::isfinite(frame.band.reference_disparity_px) &&
        std::isfinite(frame.band.increment_rows_per_px) &&
        frame.band.increment_rows_per_px > 0.0)) {
    throw std::invalid_argument("ground profile: unusable floor band");
  }
  const int n_rows = disparity.rows;
  rows.interval.assign(n_rows, DisparityInterval::Empty());
  rows.line_disparity_px.assign(n_rows, kNaN);
  stats_.ok = false;
  stats_.segments = 0;
  stats_.seen_to_m = 0.0;
  stats_.max_slope_rad = 0.0;
  stats_.knot_depth_m.clear();
  stats_.knot_height_m.clear();

  const double fb = frame.geometry.focal_px * frame.geometry.baseline_m;
  const double bc = frame.geometry.baseline_m * std::cos(frame.pitch_rad);
  const double spread =
      std::clamp(options_.noise_sigmas * noise_px_, options_.min_spread_px, options_.max_spread_px);
  stats_.noise_px = noise_px_;
  auto set_row = [&](int v, double d) {
    rows.line_disparity_px[v] = d;
    rows.interval[v] = {d - spread, d + spread};
  };
  // Rows below the nearest knot: the calibrated band. The nearest knot is
  // the floor of the bottom row.
  const double d_bottom = FloorDisparityAtRow(frame.band, n_rows - 1);
  if (!(d_bottom > frame.min_disparity_px)) return stats_;
  const double depth0 = fb / d_bottom;
  const double depth_range = fb / frame.min_disparity_px;  // the farthest sampled
  const double depth_end = depth_range + options_.knot_spacing_m;
  const int segments = std::min(
      kMaxSegments, static_cast<int>(std::ceil((depth_end - depth0) / options_.knot_spacing_m)));
  const std::size_t most = static_cast<std::size_t>((n_rows / options_.row_step + 1) *
                                                    (disparity.cols / options_.column_step + 1));
  // Collect writes at most one sample per sampled position.
  if (collected_.size() < most) {
    collected_.resize(most);
    sorted_.reserve(most);
  }
  if (segment_begin_.size() < static_cast<std::size_t>(kMaxSegments) + 1) {
    segment_begin_.reserve(kMaxSegments + 1);
  }
  // The slope limit holds in the robot's frame (forward distance); in depth
  // along the pitched optical axis an up slope looks a little steeper.
  const double t = std::tan(options_.slope_limit_rad);
  const double tp = std::tan(frame.pitch_rad);
  const double c = std::cos(frame.pitch_rad);
  const double tan_up = t / (c * std::max(1e-6, 1.0 - t * tp));
  const double tan_down = t / (c * (1.0 + t * tp));
  // No profile within the limits comes higher or lower than this at depth
  // Z: reach (Z - depth0), and a sample's tolerance (see Collect).
  const double reach = kVoteMargin * std::max(tan_up, tan_down);
  segment_begin_.assign(segments + 1, 0);
  if (disparity.type() == CV_32FC1) {
    Collect<float>(disparity, frame, depth0, bc, reach, segments);
  } else {
    Collect<std::uint8_t>(disparity, frame, depth0, bc, reach, segments);
  }
  Bucket(segments);

  // Depth Z and height H to the row of the compensated frame.
  auto row_of = [&](double depth, double height) {
    const double d = fb / depth;
    return FloorRow(frame.band, d) - height * d / bc;
  };
  const int sampled_columns =
      (disparity.cols + options_.column_step - 1 - options_.column_step / 2) / options_.column_step;

  double z0 = depth0, h0 = 0.0;
  double v0 = row_of(z0, h0);
  stats_.knot_depth_m.push_back(z0);
  stats_.knot_height_m.push_back(h0);
  double previous_slope = 0.0;  // the calibrated floor's before the first
  for (int j = 0; j < segments; ++j) {
    double slope = 0.0, offset = 0.0;
    int inliers = 0;
    // The start height may move as far as the last segment's slope stays
    // within the limit; the first knot stays on the calibrated floor.
    double offset_lo = 0.0, offset_hi = 0.0;
    if (j > 0) {
      const double hp = stats_.knot_height_m[j - 1];
      offset_lo = hp - tan_down * options_.knot_spacing_m - h0;
      offset_hi = hp + tan_up * options_.knot_spacing_m - h0;
    }
    if (!FitSegment(j, h0, tan_up, tan_down, offset_lo, offset_hi, previous_slope, slope, offset,
                    inliers)) {
      break;
    }
    const double z1 = z0 + options_.knot_spacing_m;
    double h1 = h0 + offset + slope * options_.knot_spacing_m;
    double v1 = row_of(z1, h1);
    if (!(v1 < v0)) {
      // A slope falling away at a grazing angle, fitted a little too low:
      // the ground is at most as low as the ray that still sees it.
      v1 = v0 - kGrazingRows;
      const double d1 = fb / z1;
      h1 = (FloorRow(frame.band, d1) - v1) * bc / d1;
      if ((h1 - h0) / options_.knot_spacing_m < -tan_down) break;  // hidden
    }
    if (std::abs(h1) > options_.max_height_m) break;
    // Support is judged over the part of the segment within the range (the
    // last one reaches past the farthest disparity sampled).
    const double in_range = std::clamp((depth_range - z0) / options_.knot_spacing_m, 0.0, 1.0);
    const double v_end = row_of(z0 + in_range * options_.knot_spacing_m,
                                h0 + offset + slope * in_range * options_.knot_spacing_m);
    const double rows_sampled =
        std::min((v0 - v_end) / options_.row_step, static_cast<double>(options_.rows_per_segment));
    const double slots = std::max(1.0, rows_sampled) * sampled_columns;
    if (inliers < in_range * options_.min_support_pixels ||
        inliers < options_.min_support_fraction * slots) {
      break;
    }
    ++stats_.segments;
    if (j > 0) stats_.knot_height_m.back() = h0 + offset;
    stats_.knot_depth_m.push_back(z1);
    stats_.knot_height_m.push_back(h1);
    z0 = z1;
    h0 = h1;
    v0 = v1;
    previous_slope = slope;
  }
  stats_.ok = stats_.segments > 0;
  stats_.seen_to_m = z0;
  // Seen to the range's end (or ended in the last segment, whose few far
  // rows often cannot carry a fit): the ground goes on as before, rows only
  // (nothing there is free), as far as the band reaches into the range.
  // Without it the rows beyond the last knot keep every pixel their noise
  // throws into the farthest bins: at 1 px of noise, enough for an obstacle.
  if (stats_.segments >= 2 && z0 + options_.knot_spacing_m >= depth_range) {
    const double d_end =
        std::max(frame.min_disparity_px - spread, kExtendMinFraction * frame.min_disparity_px);
    const double z_end = std::max(fb / d_end, z0 + options_.knot_spacing_m);
    stats_.knot_depth_m.push_back(z_end);
    stats_.knot_height_m.push_back(std::clamp(h0 + previous_slope * (z_end - z0),
                                              -options_.max_height_m, options_.max_height_m));
  }
  // The steepest segment, back from depth to the robot's forward distance.
  for (int k = 0; k < stats_.segments; ++k) {
    const double slope =
        (stats_.knot_height_m[k + 1] - stats_.knot_height_m[k]) / options_.knot_spacing_m;
    const double ground_slope = std::atan(slope * c / (1.0 + slope * c * tp));
    if (std::abs(ground_slope) > std::abs(stats_.max_slope_rad)) {
      stats_.max_slope_rad = ground_slope;
    }
  }

  // Row by row: the band below the first knot, then each segment's line.
  const double first_knot_row = row_of(stats_.knot_depth_m[0], 0.0);
  for (int v = n_rows - 1; v >= 0 && v >= first_knot_row; --v) {
    set_row(v, FloorDisparityAtRow(frame.band, v));
  }
  for (int k = 0; k + 1 < static_cast<int>(stats_.knot_depth_m.size()); ++k) {
    const double za = stats_.knot_depth_m[k], zb = stats_.knot_depth_m[k + 1];
    const double va = row_of(za, stats_.knot_height_m[k]);
    const double vb = row_of(zb, stats_.knot_height_m[k + 1]);
    const double da = fb / za, db = fb / zb;
    const int top = std::max(0, static_cast<int>(std::ceil(vb)));
    const int bottom = std::min(n_rows - 1, static_cast<int>(std::floor(va)));
    for (int v = bottom; v >= top; --v) set_row(v, da + (db - da) * (va - v) / (va - vb));
  }

  // The noise of this frame's floor points about the profile, for the
  // next frame's band and fit: measured on the nearest segments only, where
  // the robot's own floor is (ground farther out that the profile does not
  // follow, a slope steeper than the limit, would otherwise widen the band
  // that lets it pass).
  residuals_.clear();
  const double window = options_.noise_sigmas * noise_px_ + kNoiseWindowMarginPx;
  if (residuals_.capacity() < kNoiseSamples) residuals_.reserve(kNoiseSamples);
  const int near_segments = std::min(stats_.segments, kNoiseSegments);
  const std::size_t near_end = static_cast<std::size_t>(segment_begin_[near_segments]);
  // At most kNoiseSamples of their pixels, evenly over those segments: of
  // the pixels the samples stand for, one every 'stride'.
  std::size_t pixels = 0;
  for (std::size_t i = 0; i < near_end; ++i) pixels += static_cast<std::size_t>(sorted_[i].weight);
  const std::size_t stride = pixels / kNoiseSamples + 1;
  std::size_t next = 0;  // the next pixel taken
  std::size_t end = 0;   // past the current sample's pixels
  for (std::size_t i = 0; i < near_end; ++i) {
    const Sample& s = sorted_[i];
    end += static_cast<std::size_t>(s.weight);
    if (next >= end) continue;
    const std::size_t taken = (end - next + stride - 1) / stride;
    next += taken * stride;
    const double line = rows.line_disparity_px[static_cast<int>(s.v)];
    if (!std::isfinite(line)) continue;
    const double r = std::abs(s.d - line);
    if (!(r <= window)) continue;
    const std::size_t copies = std::min(taken, kNoiseSamples - residuals_.size());
    residuals_.insert(residuals_.end(), copies, static_cast<float>(r));
  }
  if (static_cast<int>(residuals_.size()) >= kMinNoiseSamples) {
    auto mid = residuals_.begin() + residuals_.size() / 2;
    std::nth_element(residuals_.begin(), mid, residuals_.end());
    double measured = kMadToStd * static_cast<double>(*mid);
    if (disparity.type() == CV_8UC1) {
      measured = std::sqrt(std::max(0.0, measured * measured - kByteQuantisationVar));
    }
    noise_px_ = std::clamp(measured, kMinNoisePx, kMaxNoisePx);
  }
  return stats_;
}

}  // namespace xhmap::xh
