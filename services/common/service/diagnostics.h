#ifndef XHMAP_SERVICE_DIAGNOSTICS_H_
#define XHMAP_SERVICE_DIAGNOSTICS_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "DiagnosticArrayPubSubTypes.h"
#include "services/common/dds/endpoints.h"

namespace xhmap::service {

// diagnostic_msgs/DiagnosticStatus levels.
enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

// One status line of a service, as key/value pairs in insertion order.
struct Status {
  Level level = Level::kOk;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;

  void Add(const std::string& key, const std::string& value) { values.emplace_back(key, value); }
  void Add(const std::string& key, double value);
  void Add(const std::string& key, std::uint64_t value);
  // Raises the level (never lowers it) and appends 'why' to the message.
  void Raise(Level level, const std::string& why);
};

// When a status report is due: once per 'period', and at once when what
// it reports has changed (a monitor then sees a state change within a
// frame, not up to a period later), but never twice within 'min_gap', so
// an input that flaps cannot flood the topic.
class ReportSchedule {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::chrono::milliseconds kMinGap{100};

  // The first report is due at once.
  explicit ReportSchedule(std::chrono::milliseconds period, Clock::time_point now = Clock::now(),
                          std::chrono::milliseconds min_gap = kMinGap);

  bool Due(Clock::time_point now, bool changed = false) const {
    return now >= next_ || (changed && now >= last_ + min_gap_);
  }
  // A report went out at 'now': the next one is due a period later.
  void Reported(Clock::time_point now);

 private:
  std::chrono::milliseconds period_;
  std::chrono::milliseconds min_gap_;
  Clock::time_point last_;
  Clock::time_point next_;
};

// The environment variable naming the file where DiagnosticsPublisher
// leaves each status it publishes (services/common/health: level, time,
// message), for a health check without DDS such as xhmap-health in a
// container. Unset or empty: no file.
inline constexpr char kHealthFileVariable[] = "XHMAP_HEALTH_FILE";

// Publishes one DiagnosticArray per call on rt/diagnostics ("default" QoS),
// when its ReportSchedule says so (Due()), and replaces the health file
// (kHealthFileVariable) with the same status. A health file that cannot be
// written is reported on standard error once until it can be again; the
// service runs on.
class DiagnosticsPublisher {
 public:
  DiagnosticsPublisher(dds::Participant& participant, const std::string& topic, std::string name,
                       std::string hardware_id,
                       std::chrono::milliseconds period = std::chrono::seconds(1));

  bool Due(std::chrono::steady_clock::time_point now, bool changed = false) const {
    return schedule_.Due(now, changed);
  }
  void Publish(const Status& status, std::chrono::steady_clock::time_point now);

 private:
  dds::Writer<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType> writer_;
  std::string name_;
  std::string hardware_id_;
  ReportSchedule schedule_;
  std::string health_file_;
  bool health_file_failing_ = false;
  diagnostic_msgs::msg::dds_::DiagnosticArray_ message_;
};

// Stamps a std_msgs Header field by field from a wall-clock time [s].
template <typename Time>
void SetStamp(Time& stamp, double time_s) {
  const double sec = static_cast<double>(static_cast<std::int64_t>(time_s));
  stamp.sec(static_cast<std::int32_t>(sec));
  stamp.nanosec(static_cast<std::uint32_t>((time_s - sec) * 1e9));
}

// Seconds since the Unix epoch.
double WallTime();

// Resident memory of this process [MB] (VmRSS, 10^6 bytes); 0 when
// /proc is not readable.
double ResidentMegabytes();

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_DIAGNOSTICS_H_
