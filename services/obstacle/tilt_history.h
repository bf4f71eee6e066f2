#ifndef XHMAP_OBSTACLE_TILT_HISTORY_H_
#define XHMAP_OBSTACLE_TILT_HISTORY_H_

#include <array>
#include <cstddef>

#include "services/obstacle/xh/xh_types.h"

namespace xhmap::obstacle {

// The last IMU tilt samples, to pair each disparity frame with the sample
// nearest in time not after it. Fixed capacity, no allocation.
class TiltHistory {
 public:
  static constexpr std::size_t kCapacity = 256;

  // One sample: its tilt and, when the IMU measured it, the roll rate.
  struct Entry {
    double stamp_s = 0.0;
    geometry::RollPitch tilt;
    bool has_roll_rate = false;
    double roll_rate_radps = 0.0;  // [rad/s]
  };

  // Samples may arrive out of order; an older one than the newest kept is
  // still inserted in time order.
  void Add(double stamp_s, const geometry::RollPitch& tilt);
  void Add(const Entry& entry);

  // The newest sample with stamp <= time_s; false when there is none.
  bool At(double time_s, geometry::RollPitch& tilt, double& stamp_s) const;
  bool At(double time_s, Entry& entry) const;

  std::size_t size() const { return size_; }
  void Clear() { size_ = 0; }

 private:
  // Sorted by stamp, oldest first, in a ring starting at begin_.
  std::array<Entry, kCapacity> ring_{};
  std::size_t begin_ = 0;
  std::size_t size_ = 0;

  const Entry& Get(std::size_t i) const { return ring_[(begin_ + i) % kCapacity]; }
  Entry& Get(std::size_t i) { return ring_[(begin_ + i) % kCapacity]; }
};

// The tilt one disparity frame is processed with.
struct TiltPairing {
  geometry::RollPitch tilt;  // the IMU's when live, else the fallback (the calibrated tilt)
  bool live = false;         // an IMU sample at most the timeout older than the frame
  double age_s = -1.0;       // [s] frame minus sample stamp; -1 when no sample is at or before it
  bool predicted = false;    // the roll was carried forward with the sample's roll rate
};

// Pairs a frame stamped 'time_s' with the newest sample not after it; that
// sample is live when it is at most 'timeout_s' older. Otherwise 'fallback'.
// A live sample with a roll rate gives the roll predicted at the frame
// time: roll + rate * (age + latency_s), latency_s [s] being how late the
// IMU's angles are on their stamps (a lagging filter). Without a rate the
// roll is used as it is.
TiltPairing PairTilt(const TiltHistory& history, double time_s, double timeout_s,
                     const geometry::RollPitch& fallback, double latency_s = 0.0);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_TILT_HISTORY_H_
