#include "services/tilt/core/csv_source.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "services/common/geometry/angles.h"
#include "services/common/text/bounded_line.h"
#include "services/common/text/fields.h"
#include "services/tilt/core/accel_tilt.h"

namespace xhmap::tilt {
namespace {

using geometry::kPi;
// Slack on the angle ranges for values written with rounding [rad].
constexpr double kAngleSlack_rad = 1e-9;
// A row is due this early [s], so rounding of clock values (a double holds
// epoch seconds to about 0.2 us) cannot hold it back by one call.
constexpr double kDueSlack_s = 1e-6;

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields = text::Split(line, ',');
  for (std::string& field : fields) field = text::Trim(field);
  return fields;
}

// What is wrong with a row's stamp after 'previous' (null for the first
// row), or "". Bounded stamps at least kMinTiltLogStep_s apart keep every
// difference, the loop period and the passes through the log finite and
// well away from zero.
std::string StampProblem(double stamp_s, const double* previous_s) {
  std::ostringstream problem;
  if (!(std::abs(stamp_s) <= kMaxTiltLogStamp_s)) {
    problem << "is outside [" << -kMaxTiltLogStamp_s << ", " << kMaxTiltLogStamp_s << "] s";
  } else if (previous_s != nullptr && !(stamp_s > *previous_s)) {
    problem << "is not after the previous row's " << *previous_s << " s (stamps must increase)";
  } else if (previous_s != nullptr && !(stamp_s - *previous_s >= kMinTiltLogStep_s)) {
    problem << "is only " << stamp_s - *previous_s << " s after the previous row's " << *previous_s
            << " s (rows must be at least " << kMinTiltLogStep_s << " s apart)";
  }
  return problem.str();
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ",") + n;
  return out;
}

}  // namespace

TiltLog ParseTiltCsv(std::istream& in, const std::string& name) {
  const std::vector<std::string> angle_columns = {"t", "roll", "pitch"};
  const std::vector<std::string> accel_columns = {"t", "ax", "ay", "az"};
  auto fail = [&name](long long line, const std::string& problem) {
    return TiltSourceError(name + ":" + std::to_string(line) + ": " + problem);
  };

  TiltLog log;
  const std::vector<std::string>* columns = nullptr;
  std::string raw_line;
  long long line_number = 0;
  for (;;) {
    const text::LineRead read = text::ReadBoundedLine(in, kMaxTiltCsvLineChars, &raw_line);
    if (read == text::LineRead::kEnd) break;
    ++line_number;
    if (read == text::LineRead::kTooLong) {
      throw fail(line_number, "longer than " + std::to_string(kMaxTiltCsvLineChars) +
                                  " characters (the most a tilt log line may hold)");
    }
    const std::string line = text::Trim(raw_line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitFields(line);

    if (columns == nullptr) {
      if (fields == angle_columns) {
        columns = &angle_columns;
        log.format = CsvFormat::kAngles;
      } else if (fields == accel_columns) {
        columns = &accel_columns;
        log.format = CsvFormat::kAccel;
      } else {
        throw fail(line_number,
                   "the header must be 't,roll,pitch' (s, rad, rad) or 't,ax,ay,az' (s, m/s^2), "
                   "got '" +
                       line + "'");
      }
      continue;
    }

    if (fields.size() != columns->size()) {
      throw fail(line_number, "expected " + std::to_string(columns->size()) + " fields (" +
                                  Join(*columns) + "), got " + std::to_string(fields.size()));
    }
    std::vector<double> values(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (!text::ParseFinite(fields[i], &values[i])) {
        throw fail(line_number,
                   (*columns)[i] + ": expected a finite number, got '" + fields[i] + "'");
      }
    }
    TiltSample s;
    s.stamp_s = values[0];
    const std::string stamp_problem =
        StampProblem(s.stamp_s, log.samples.empty() ? nullptr : &log.samples.back().stamp_s);
    if (!stamp_problem.empty()) throw fail(line_number, "t: " + fields[0] + " s " + stamp_problem);
    if (log.format == CsvFormat::kAngles) {
      s.roll_rad = values[1];
      s.pitch_rad = values[2];
      if (std::abs(s.roll_rad) > kPi + kAngleSlack_rad) {
        throw fail(line_number, "roll: " + fields[1] + " is outside [-pi, pi] (radians expected)");
      }
      if (std::abs(s.pitch_rad) > 0.5 * kPi + kAngleSlack_rad) {
        throw fail(line_number,
                   "pitch: " + fields[2] + " is outside [-pi/2, pi/2] (radians expected)");
      }
      s.roll_rad = geometry::WrapAngle(s.roll_rad);
      s.pitch_rad = std::clamp(s.pitch_rad, -0.5 * kPi, 0.5 * kPi);
    } else {
      s.accel_mps2 = Eigen::Vector3d(values[1], values[2], values[3]);
      s.has_accel = true;
      geometry::RollPitch rp;
      if (RollPitchFromAccel(s.accel_mps2, &rp) != SampleStatus::kOk) {
        throw fail(line_number, "ax, ay, az: the acceleration is too small to give a direction");
      }
      s.roll_rad = rp.roll_rad;
      s.pitch_rad = rp.pitch_rad;
    }
    log.samples.push_back(s);
  }
  if (in.bad()) throw TiltSourceError(name + ": read error");
  if (columns == nullptr) throw TiltSourceError(name + ": empty (no header line)");
  if (log.samples.empty()) throw TiltSourceError(name + ": no data rows after the header");
  return log;
}

TiltLog LoadTiltCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TiltSourceError(path + ": cannot be opened for reading");
  return ParseTiltCsv(in, path);
}

CsvTiltSource::CsvTiltSource(const CsvSourceOptions& options)
    : CsvTiltSource(LoadTiltCsv(options.path), options.loop) {}

CsvTiltSource::CsvTiltSource(TiltLog log, bool loop) : log_(std::move(log)), loop_(loop) {
  const auto& rows = log_.samples;
  if (rows.empty()) throw TiltSourceError("tilt log: no rows to replay");
  // A log built in code gets the checks ParseTiltCsv makes.
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string problem = StampProblem(rows[i].stamp_s, i ? &rows[i - 1].stamp_s : nullptr);
    if (!problem.empty()) {
      std::ostringstream message;
      message << "tilt log: row " << i + 1 << ": t: " << rows[i].stamp_s << " s " << problem;
      throw TiltSourceError(message.str());
    }
  }
  if (loop_) {
    if (rows.size() < 2) throw TiltSourceError("tilt log: looping needs at least two rows");
    const double span_s = rows.back().stamp_s - rows.front().stamp_s;
    cycle_s_ = span_s + span_s / static_cast<double>(rows.size() - 1);
    // Past this many passes, pass * rows would not fit the row counter.
    max_passes_ = std::ldexp(1.0, 62) / static_cast<double>(rows.size());
  }
}

bool CsvTiltSource::Finished() const {
  return !loop_ && next_row_ >= static_cast<long long>(log_.samples.size());
}

std::optional<TiltSample> CsvTiltSource::Next(double now_s) {
  if (!std::isfinite(now_s)) return std::nullopt;
  if (!started_) {
    started_ = true;
    start_s_ = now_s;
  }
  const auto& rows = log_.samples;
  const long long n = static_cast<long long>(rows.size());
  const double elapsed_s = now_s - start_s_ + kDueSlack_s;
  if (!(elapsed_s >= 0.0) || !std::isfinite(elapsed_s) || Finished()) return std::nullopt;

  long long pass = 0;
  double within_s = elapsed_s;
  if (loop_) {
    // fmod is exact, so within_s lies in [0, cycle_s_) whatever the clock.
    within_s = std::fmod(elapsed_s, cycle_s_);
    const double passes = std::round((elapsed_s - within_s) / cycle_s_);
    if (!(passes < max_passes_)) return std::nullopt;
    pass = static_cast<long long>(passes);
  }
  // Latest row of this pass whose offset from the first row is <= within_s.
  const double due_stamp_s = rows.front().stamp_s + within_s;
  const auto after =
      std::upper_bound(rows.begin(), rows.end(), due_stamp_s,
                       [](double t, const TiltSample& row) { return t < row.stamp_s; });
  const long long index = std::max<long long>(0, (after - rows.begin()) - 1);
  const long long due_row = pass * n + index;
  if (due_row < next_row_) return std::nullopt;

  skipped_rows_ += static_cast<std::size_t>(due_row - next_row_);
  next_row_ = due_row + 1;
  TiltSample s = rows[static_cast<std::size_t>(index)];
  s.stamp_s = start_s_ + static_cast<double>(pass) * cycle_s_ + (s.stamp_s - rows.front().stamp_s);
  return s;
}

}  // namespace xhmap::tilt
