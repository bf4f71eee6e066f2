#ifndef XHMAP_UKF_SIGMA_SCHEMES_TESTING_H_
#define XHMAP_UKF_SIGMA_SCHEMES_TESTING_H_

// Test support only: the sigma-point schemes the scheme-parameterised tests
// run over.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/obstacle/ukf/sigma_points.h"

namespace xhmap::ukf::testing {

// Simon's points; Julier's with kappa 1, 0.5 and -1; Merwe's with alpha 0.5
// (kappa 1 and 0) and with a tiny alpha (large opposite weights).
inline std::vector<SigmaPointOptions> TestSchemes() {
  return {SigmaPointOptions{SigmaScheme::kSimon, 1, 2, 0},
          SigmaPointOptions{SigmaScheme::kJulier, 1, 2, 1},
          SigmaPointOptions{SigmaScheme::kJulier, 1, 2, 0.5},
          SigmaPointOptions{SigmaScheme::kJulier, 1, 2, -1},
          SigmaPointOptions{SigmaScheme::kMerwe, 0.5, 2, 1},
          SigmaPointOptions{SigmaScheme::kMerwe, 0.5, 2, 0},
          SigmaPointOptions{SigmaScheme::kMerwe, 1e-3, 2, 0}};
}

// The name of a scheme-parameterised test: the scheme and the parameter's
// index ("julier_2"), so that a failure names the scheme (gtest's default
// is the index alone).
inline std::string SchemeTestName(const ::testing::TestParamInfo<SigmaPointOptions>& info) {
  return std::string(ToString(info.param.scheme)) + "_" + std::to_string(info.index);
}

}  // namespace xhmap::ukf::testing

#endif  // XHMAP_UKF_SIGMA_SCHEMES_TESTING_H_
