#include "services/obstacle/tilt_history.h"

namespace xhmap::obstacle {

void TiltHistory::Add(double stamp_s, const geometry::RollPitch& tilt) {
  Entry e;
  e.stamp_s = stamp_s;
  e.tilt = tilt;
  Add(e);
}

void TiltHistory::Add(const Entry& entry) {
  const double stamp_s = entry.stamp_s;
  if (size_ == kCapacity) {  // drop the oldest
    begin_ = (begin_ + 1) % kCapacity;
    --size_;
  }
  // Insertion from the back: samples nearly always arrive in order.
  std::size_t i = size_;
  while (i > 0 && Get(i - 1).stamp_s > stamp_s) {
    Get(i) = Get(i - 1);
    --i;
  }
  Get(i) = entry;
  ++size_;
}

bool TiltHistory::At(double time_s, Entry& entry) const {
  for (std::size_t i = size_; i > 0; --i) {
    const Entry& e = Get(i - 1);
    if (e.stamp_s <= time_s) {
      entry = e;
      return true;
    }
  }
  return false;
}

bool TiltHistory::At(double time_s, geometry::RollPitch& tilt, double& stamp_s) const {
  Entry e;
  if (!At(time_s, e)) return false;
  tilt = e.tilt;
  stamp_s = e.stamp_s;
  return true;
}

TiltPairing PairTilt(const TiltHistory& history, double time_s, double timeout_s,
                     const geometry::RollPitch& fallback, double latency_s) {
  TiltPairing p;
  p.tilt = fallback;
  TiltHistory::Entry e;
  if (!history.At(time_s, e)) return p;
  p.age_s = time_s - e.stamp_s;
  if (p.age_s <= timeout_s) {
    p.tilt = e.tilt;
    p.live = true;
    if (e.has_roll_rate) {
      p.tilt.roll_rad += e.roll_rate_radps * (p.age_s + latency_s);
      p.predicted = true;
    }
  }
  return p;
}

}  // namespace xhmap::obstacle
