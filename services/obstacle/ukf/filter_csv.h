#ifndef XHMAP_UKF_FILTER_CSV_H_
#define XHMAP_UKF_FILTER_CSV_H_

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/obstacle/ukf/sigma_points.h"
#include "services/obstacle/ukf/stereo_models.h"

// The core of xhmap-ukf-filter: filters a CSV of stereo measurements so the
// filter can be compared with any other implementation.
namespace xhmap::ukf {

enum class FilterModel {
  kConstantPosition,  // state [Z, X]
  kConstantVelocity,  // state [X, Z, vX, vZ]
};

struct FilterCsvOptions {
  // No defaults: the focal length and baseline must be given.
  geometry::StereoIntrinsics camera{0.0, 0.0, 0.0, 0.0};
  FilterModel model = FilterModel::kConstantPosition;
  SigmaPointOptions sigma_points;
  // Diagonals of Q (added once per step), R [px^2] and P0; empty means the
  // default of the model (see --help). x0 empty: the state is
  // triangulated from the first measurement (velocities 0).
  std::vector<double> q;
  std::vector<double> r;
  std::vector<double> x0;
  std::vector<double> p0;
};

// Options that parse but do not fit together: the message names the option.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A bad input line: the message names the line number.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Fills empty q, r, p0 with the model's defaults and checks all sizes and
// values (focal * baseline must be finite). Throws UsageError.
FilterCsvOptions CompleteFilterCsvOptions(const FilterCsvOptions& options);

// What an input line may hold: times within +-kMaxCsvTime_s [s] (room for
// epoch seconds, and every dt finite), at most kMaxCsvLineChars characters.
inline constexpr double kMaxCsvTime_s = 1e10;
inline constexpr std::size_t kMaxCsvLineChars = 4096;

// One measurement line "t,d,u" (spaces around fields allowed).
struct CsvMeasurement {
  double t_s = 0.0;
  double d_px = 0.0;
  double u_px = 0.0;
};

// Parses one non-empty line. Throws InputError naming 'line_number' unless
// the line has three finite numbers, |t| <= kMaxCsvTime_s and d > 0.
CsvMeasurement ParseMeasurementLine(const std::string& line, long long line_number);

std::string FilterCsvHeader(FilterModel model);

// "t,state...,covariance row-major..." with 17 significant digits.
std::string FormatRow(double t_s, const double* state, int n, const double* covariance);

// Reads every line from 'in' and writes the header and one row per
// measurement to 'out'. The first line may be a header (its first field is
// not a number); blank lines and lines starting with '#' are skipped. Each
// measurement is one predict + update, with dt the difference to the
// previous measurement's t (0 for the first). A step the filter refuses is
// reported on 'err' with its line number and its row holds the state the
// filter kept. Returns the number of refused steps (saturating at INT_MAX).
// Throws InputError on a bad line (t decreasing, a line longer than
// kMaxCsvLineChars, a first measurement with no finite position included),
// UsageError on bad options.
int RunFilterCsv(const FilterCsvOptions& options, std::istream& in, std::ostream& out,
                 std::ostream& err);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_FILTER_CSV_H_
