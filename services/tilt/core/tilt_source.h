#ifndef XHMAP_TILT_TILT_SOURCE_H_
#define XHMAP_TILT_TILT_SOURCE_H_

#include <optional>
#include <stdexcept>

#include "services/tilt/core/tilt_sample.h"

namespace xhmap::tilt {

// A source that cannot be opened or read. The message names the file (and
// line, for logs) and what was wrong.
class TiltSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where raw tilt readings come from. Samples are in the sensor frame with
// variances 0; TiltEstimator turns them into filtered base_link tilt.
class TiltSource {
 public:
  virtual ~TiltSource() = default;

  // Returns the reading for time 'now_s' [s, caller's clock, increasing], or
  // nullopt when there is nothing new (a replay between rows or finished).
  // Throws TiltSourceError when a device cannot be read.
  virtual std::optional<TiltSample> Next(double now_s) = 0;

  // True once Next() will never return a sample again.
  virtual bool Finished() const { return false; }
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_TILT_SOURCE_H_
