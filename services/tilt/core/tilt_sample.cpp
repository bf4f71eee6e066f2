#include "services/tilt/core/tilt_sample.h"

namespace xhmap::tilt {

const char* ToString(SampleStatus status) {
  switch (status) {
    case SampleStatus::kOk:
      return "ok";
    case SampleStatus::kNonFinite:
      return "non-finite value";
    case SampleStatus::kDegenerate:
      return "norm too small to give a direction";
    case SampleStatus::kAccelOutOfRange:
      return "acceleration magnitude too far from gravity";
  }
  return "unknown status";
}

}  // namespace xhmap::tilt
