#include "services/obstacle/ukf/unscented_kalman_filter.h"

namespace xhmap::ukf {

const char* ToString(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kInvalidArgument:
      return "invalid argument";
    case Status::kInvalidMeasurement:
      return "invalid measurement";
    case Status::kNotPositiveDefinite:
      return "covariance not positive definite";
    case Status::kOutsideModelDomain:
      return "sigma point outside the measurement model's domain";
    case Status::kNonFiniteResult:
      return "model produced a non-finite value";
  }
  return "unknown status";
}

}  // namespace xhmap::ukf
