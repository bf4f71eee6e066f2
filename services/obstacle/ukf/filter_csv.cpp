#include "services/obstacle/ukf/filter_csv.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>

#include "services/common/text/bounded_line.h"
#include "services/common/text/fields.h"

namespace xhmap::ukf {
namespace {

// Strict: the whole text, spaces around it aside, one finite number.
bool ParseNumber(const std::string& text, double* value) {
  return text::ParseFinite(text::Trim(text), value);
}

int StateDim(FilterModel model) { return model == FilterModel::kConstantPosition ? 2 : 4; }

const char* ModelName(FilterModel model) {
  return model == FilterModel::kConstantPosition ? "const-position" : "const-velocity";
}

enum class Sign { kAny, kNonNegative, kPositive };

void CheckList(const std::string& option, const std::vector<double>& list, std::size_t size,
               Sign sign, FilterModel model) {
  if (list.size() != size) {
    std::ostringstream why;
    why << option << ": expected " << size << " values for --model " << ModelName(model) << ", got "
        << list.size();
    throw UsageError(why.str());
  }
  for (double v : list) {
    if (sign == Sign::kPositive && !(v > 0.0)) throw UsageError(option + ": values must be > 0");
    if (sign == Sign::kNonNegative && !(v >= 0.0)) {
      throw UsageError(option + ": values must be >= 0");
    }
  }
}

template <typename Filter, typename StateModel, typename MeasurementModel>
int Run(const FilterCsvOptions& o, std::istream& in, std::ostream& out, std::ostream& err) {
  constexpr int kN = StateModel::kStateDim;
  using State = typename Filter::State;
  using StateCovariance = typename Filter::StateCovariance;
  const StateCovariance Q = Eigen::Map<const State>(o.q.data()).asDiagonal();
  const StereoMeasurementCovariance R = Eigen::Map<const Eigen::Vector2d>(o.r.data()).asDiagonal();
  const StateCovariance P0 = Eigen::Map<const State>(o.p0.data()).asDiagonal();
  MeasurementModel h;
  h.camera = o.camera;
  Filter filter(o.sigma_points);

  out << FilterCsvHeader(o.model) << '\n';
  int refused = 0;
  bool started = false;
  bool header_allowed = true;
  double previous_t = 0.0;
  std::string line;
  long long line_number = 0;
  for (;;) {
    const text::LineRead read = text::ReadBoundedLine(in, kMaxCsvLineChars, &line);
    if (read == text::LineRead::kEnd) break;
    ++line_number;
    if (read == text::LineRead::kTooLong) {
      throw InputError("line " + std::to_string(line_number) + ": longer than " +
                       std::to_string(kMaxCsvLineChars) + " characters (not a 't,d,u' line)");
    }
    const std::string trimmed = text::Trim(line);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    if (header_allowed) {
      header_allowed = false;
      double ignored = 0.0;
      if (!ParseNumber(text::Split(trimmed, ',')[0], &ignored)) continue;
    }
    const CsvMeasurement m = ParseMeasurementLine(trimmed, line_number);
    if (!started) {
      State x0;
      if (o.x0.empty()) {
        StereoPoint p;
        if (!Triangulate(o.camera, StereoMeasurement(m.d_px, m.u_px), R, &p)) {
          throw InputError("line " + std::to_string(line_number) +
                           ": cannot triangulate the first measurement");
        }
        if (!std::isfinite(p.z_m) || !std::isfinite(p.x_m)) {
          std::ostringstream why;
          why << "line " << line_number
              << ": cannot triangulate the first measurement (d = " << m.d_px
              << " px gives no finite position)";
          throw InputError(why.str());
        }
        x0.setZero();
        x0[StateModel::kZ] = p.z_m;
        x0[StateModel::kX] = p.x_m;
      } else {
        x0 = Eigen::Map<const State>(o.x0.data());
      }
      const Status reset = filter.Reset(x0, P0);
      if (reset != Status::kOk) {
        throw UsageError(std::string("--x0/--p0: initial state refused: ") + ToString(reset));
      }
      previous_t = m.t_s;
      started = true;
    }
    const double dt = m.t_s - previous_t;
    if (dt < 0.0) {
      std::ostringstream why;
      why << "line " << line_number << ": t = " << m.t_s
          << " is before the previous t = " << previous_t;
      throw InputError(why.str());
    }
    previous_t = m.t_s;
    Status status = filter.Predict(StateModel{}, dt, Q);
    const char* stage = "predict";
    if (status == Status::kOk) {
      status = filter.Update(h, StereoMeasurement(m.d_px, m.u_px), R);
      stage = "update";
    }
    if (status != Status::kOk) {
      if (refused < std::numeric_limits<int>::max()) ++refused;
      err << "line " << line_number << ": " << stage << " refused: " << ToString(status) << '\n';
    }
    out << FormatRow(m.t_s, filter.state().data(), kN, filter.covariance().data()) << '\n';
  }
  return refused;
}

}  // namespace

FilterCsvOptions CompleteFilterCsvOptions(const FilterCsvOptions& options) {
  FilterCsvOptions o = options;
  const bool cp = o.model == FilterModel::kConstantPosition;
  if (o.q.empty())
    o.q = cp ? std::vector<double>{1e-6, 1e-6} : std::vector<double>{1e-4, 1e-4, 1e-2, 1e-2};
  if (o.r.empty()) o.r = {0.1, 0.1};
  if (o.p0.empty()) o.p0 = cp ? std::vector<double>{1e-2, 1e-2} : std::vector<double>{1, 1, 1, 1};
  const std::size_t n = static_cast<std::size_t>(StateDim(o.model));
  if (!(o.camera.focal_px > 0.0)) throw UsageError("--focal: must be > 0");
  if (!(o.camera.baseline_m > 0.0)) throw UsageError("--baseline: must be > 0");
  if (!std::isfinite(o.camera.focal_px * o.camera.baseline_m)) {
    std::ostringstream why;
    why << "--focal, --baseline: focal * baseline is not finite (" << o.camera.focal_px << " px * "
        << o.camera.baseline_m << " m)";
    throw UsageError(why.str());
  }
  CheckList("--q", o.q, n, Sign::kNonNegative, o.model);
  CheckList("--r", o.r, 2, Sign::kNonNegative, o.model);
  CheckList("--p0", o.p0, n, Sign::kPositive, o.model);
  if (!o.x0.empty()) CheckList("--x0", o.x0, n, Sign::kAny, o.model);
  const std::string problem = CheckSigmaPointOptions(o.sigma_points, static_cast<int>(n));
  if (!problem.empty()) {
    throw UsageError(std::string("--scheme ") + ToString(o.sigma_points.scheme) + ": " + problem);
  }
  return o;
}

CsvMeasurement ParseMeasurementLine(const std::string& line, long long line_number) {
  const std::string where = "line " + std::to_string(line_number) + ": ";
  const std::vector<std::string> fields = text::Split(text::Trim(line), ',');
  if (fields.size() != 3) {
    throw InputError(where + "expected 3 fields 't,d,u', got " + std::to_string(fields.size()));
  }
  static const char* const kNames[] = {"t", "d", "u"};
  double values[3];
  for (int i = 0; i < 3; ++i) {
    if (!ParseNumber(fields[i], &values[i])) {
      throw InputError(where + kNames[i] + ": expected a finite number, got '" +
                       text::Trim(fields[i]) + "'");
    }
  }
  if (!(std::abs(values[0]) <= kMaxCsvTime_s)) {
    std::ostringstream why;
    why << where << "t: " << text::Trim(fields[0]) << " s is outside [" << -kMaxCsvTime_s << ", "
        << kMaxCsvTime_s << "] s";
    throw InputError(why.str());
  }
  if (!(values[1] > 0.0)) {
    throw InputError(where + "d: disparity must be > 0, got '" + text::Trim(fields[1]) + "'");
  }
  return {values[0], values[1], values[2]};
}

std::string FilterCsvHeader(FilterModel model) {
  const std::vector<std::string> names = model == FilterModel::kConstantPosition
                                             ? std::vector<std::string>{"Z", "X"}
                                             : std::vector<std::string>{"X", "Z", "vX", "vZ"};
  std::string header = "t";
  for (const auto& n : names) header += "," + n;
  for (const auto& r : names) {
    for (const auto& c : names) header += ",P_" + r + "_" + c;
  }
  return header;
}

std::string FormatRow(double t_s, const double* state, int n, const double* covariance) {
  char buffer[32];
  std::string row;
  std::snprintf(buffer, sizeof buffer, "%.17g", t_s);
  row += buffer;
  for (int i = 0; i < n; ++i) {
    std::snprintf(buffer, sizeof buffer, ",%.17g", state[i]);
    row += buffer;
  }
  // Eigen stores column-major; a covariance is symmetric, but print the
  // element (r, c) explicitly so the order is row-major whatever it holds.
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      std::snprintf(buffer, sizeof buffer, ",%.17g", covariance[c * n + r]);
      row += buffer;
    }
  }
  return row;
}

int RunFilterCsv(const FilterCsvOptions& options, std::istream& in, std::ostream& out,
                 std::ostream& err) {
  const FilterCsvOptions o = CompleteFilterCsvOptions(options);
  if (o.model == FilterModel::kConstantPosition) {
    return Run<ConstantPositionFilter, ConstantPositionModel, ConstantPositionMeasurement>(
        o, in, out, err);
  }
  return Run<ConstantVelocityFilter, ConstantVelocityModel, ConstantVelocityMeasurement>(o, in, out,
                                                                                         err);
}

}  // namespace xhmap::ukf
