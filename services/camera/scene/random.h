#ifndef XHMAP_SCENE_RANDOM_H_
#define XHMAP_SCENE_RANDOM_H_

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "services/camera/scene/scene.h"

namespace xhmap::scene {

// The random numbers of a scene: seeds derived from the scene seed and the
// frame time, and Gaussian noise drawn through a fixed table so that every
// platform renders the same frames.

// Number of entries of NormalTable() (indexed by 16 random bits).
constexpr int kNormalTableSize = 1 << 16;

// The SplitMix64 finaliser: a well-mixed 64-bit function of 'x'.
std::uint64_t SplitMix64(std::uint64_t x);

// Seed of one noise stream ('stream' tells the kinds of noise apart) of the
// frame at 'time_s'; depends on the bits of 'time_s', not on render order.
std::uint64_t FrameSeed(std::uint64_t seed, double time_s, std::uint64_t stream);

// Standard normal quantile of p in (0, 1): a rational first guess (Acklam)
// polished by Newton steps on the normal cumulative distribution.
double NormalQuantile(double p);

// Standard normal quantiles at (i + 0.5) / kNormalTableSize. Sixteen random
// bits pick a deviate; tails are cut at about 4.3 sigma. Much cheaper than
// std::normal_distribution, and the same sequence on every platform.
const std::vector<float>& NormalTable();

// Adds Gaussian noise of 'sigma' grey levels to a CV_8UC1 image (rounded and
// clamped to [0, 255]); one 64-bit draw gives four deviates. No-op when
// sigma <= 0.
void AddImageNoise(double sigma, std::uint64_t seed, cv::Mat& image);

// Adds 'noise.disparity_sigma_px' Gaussian noise to the valid (> 0) pixels of
// a CV_32FC1 disparity and sets a 'noise.dropout_fraction' share of them to 0
// (no match); results below 0 become 0. One draw per valid pixel: the top 32
// bits decide the dropout, the low 16 bits pick the deviate. No-op when both
// are 0.
void AddDisparityNoise(const NoiseOptions& noise, std::uint64_t seed, cv::Mat& disparity);

}  // namespace xhmap::scene

#endif  // XHMAP_SCENE_RANDOM_H_
