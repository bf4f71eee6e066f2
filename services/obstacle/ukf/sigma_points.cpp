#include "services/obstacle/ukf/sigma_points.h"

#include <sstream>

namespace xhmap::ukf {

const char* ToString(SigmaScheme scheme) {
  switch (scheme) {
    case SigmaScheme::kSimon:
      return "simon";
    case SigmaScheme::kJulier:
      return "julier";
    case SigmaScheme::kMerwe:
      return "merwe";
  }
  return "unknown";
}

std::string CheckSigmaPointOptions(const SigmaPointOptions& options, int n) {
  std::ostringstream why;
  if (n < 1) {
    why << "state dimension " << n << " is not positive";
    return why.str();
  }
  if (!std::isfinite(options.alpha) || !std::isfinite(options.beta) ||
      !std::isfinite(options.kappa)) {
    return "alpha, beta and kappa must be finite";
  }
  switch (options.scheme) {
    case SigmaScheme::kSimon:
      return "";
    case SigmaScheme::kJulier:
      if (n + options.kappa <= 0.0) {
        why << "julier needs n + kappa > 0, got n = " << n << ", kappa = " << options.kappa;
      }
      return why.str();
    case SigmaScheme::kMerwe: {
      if (options.alpha <= 0.0) {
        why << "merwe needs alpha > 0, got " << options.alpha;
        return why.str();
      }
      const double scale = options.alpha * options.alpha * (n + options.kappa);
      if (!(scale > 0.0)) {
        why << "merwe needs alpha^2 (n + kappa) > 0, got n = " << n << ", alpha = " << options.alpha
            << ", kappa = " << options.kappa;
      }
      return why.str();
    }
  }
  return "unknown sigma point scheme";
}

}  // namespace xhmap::ukf
