#include "services/obstacle/tilt_history.h"

namespace xhmap::obstacle {

void TiltHistory::Add(double stamp_s, const geometry::RollPitch& tilt) {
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
  Get(i) = Entry{stamp_s, tilt};
  ++size_;
}

bool TiltHistory::At(double time_s, geometry::RollPitch& tilt, double& stamp_s) const {
  for (std::size_t i = size_; i > 0; --i) {
    const Entry& e = Get(i - 1);
    if (e.stamp_s <= time_s) {
      tilt = e.tilt;
      stamp_s = e.stamp_s;
      return true;
    }
  }
  return false;
}

TiltPairing PairTilt(const TiltHistory& history, double time_s, double timeout_s,
                     const geometry::RollPitch& fallback) {
  TiltPairing p;
  p.tilt = fallback;
  geometry::RollPitch measured;
  double stamp = 0.0;
  if (!history.At(time_s, measured, stamp)) return p;
  p.age_s = time_s - stamp;
  if (p.age_s <= timeout_s) {
    p.tilt = measured;
    p.live = true;
  }
  return p;
}

}  // namespace xhmap::obstacle
