// A measurement CSV as xhmap-ukf-filter reads it: RunFilterCsv with the
// demo camera, the model and sigma-point scheme picked by the first input
// byte. The options are valid, so the one documented failure is InputError
// (a bad line); a UsageError or any other exception escaping, or a row that
// is not finite, is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "services/common/text/fields.h"
#include "services/obstacle/ukf/filter_csv.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// Every field of every row after the header is one whole finite number.
bool RowsFinite(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double v = 0.0;
    for (const std::string& field : xhmap::text::Split(line, ',')) {
      if (!xhmap::text::ParseFinite(field, &v)) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using xhmap::ukf::SigmaScheme;
  xhmap::ukf::FilterCsvOptions options;
  options.camera.focal_px = 486.0;
  options.camera.baseline_m = 0.12;
  options.camera.cx_px = 319.5;
  options.model = data[0] & 1 ? xhmap::ukf::FilterModel::kConstantVelocity
                              : xhmap::ukf::FilterModel::kConstantPosition;
  constexpr SigmaScheme kSchemes[] = {SigmaScheme::kSimon, SigmaScheme::kJulier,
                                      SigmaScheme::kMerwe};
  options.sigma_points.scheme = kSchemes[(data[0] >> 1) % 3];
  if (options.sigma_points.scheme == SigmaScheme::kMerwe) options.sigma_points.alpha = 0.5;
  if (options.sigma_points.scheme == SigmaScheme::kJulier) options.sigma_points.kappa = 1.0;

  std::istringstream in(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
  std::ostringstream out;
  std::ostringstream err;
  int refused = 0;
  try {
    refused = xhmap::ukf::RunFilterCsv(options, in, out, err);
  } catch (const xhmap::ukf::InputError&) {
    return 0;
  }
  XHMAP_FUZZ_CHECK(refused >= 0);
  XHMAP_FUZZ_CHECK(RowsFinite(out.str()));
  return 0;
}
