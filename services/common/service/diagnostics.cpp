#include "services/common/service/diagnostics.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "services/common/health/health_file.h"

namespace xhmap::service {

static_assert(static_cast<int>(Level::kError) == health::kErrorLevel &&
                  static_cast<int>(Level::kStale) == health::kMaxLevel,
              "the health file numbers levels as diagnostic_msgs does");

void Status::Add(const std::string& key, double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", value);
  values.emplace_back(key, text);
}

void Status::Add(const std::string& key, std::uint64_t value) {
  values.emplace_back(key, std::to_string(value));
}

void Status::Raise(Level l, const std::string& why) {
  if (static_cast<int>(l) > static_cast<int>(level)) level = l;
  message = message.empty() || message == "ok" ? why : message + "; " + why;
}

ReportSchedule::ReportSchedule(std::chrono::milliseconds period, Clock::time_point now,
                               std::chrono::milliseconds min_gap)
    : period_(period), min_gap_(min_gap), last_(now - min_gap), next_(now) {}

void ReportSchedule::Reported(Clock::time_point now) {
  last_ = now;
  next_ = now + period_;
}

DiagnosticsPublisher::DiagnosticsPublisher(dds::Participant& participant, const std::string& topic,
                                           std::string name, std::string hardware_id,
                                           std::chrono::milliseconds period)
    : writer_(participant, topic, "default"),
      name_(std::move(name)),
      hardware_id_(std::move(hardware_id)),
      schedule_(period) {
  if (const char* path = std::getenv(kHealthFileVariable)) health_file_ = path;
  message_.status().resize(1);
}

void DiagnosticsPublisher::Publish(const Status& status,
                                   std::chrono::steady_clock::time_point now) {
  schedule_.Reported(now);
  const double time_s = WallTime();
  SetStamp(message_.header().stamp(), time_s);
  auto& s = message_.status()[0];
  s.level(static_cast<std::uint8_t>(status.level));
  s.name(name_);
  s.message(status.message.empty() ? "ok" : status.message);
  s.hardware_id(hardware_id_);
  s.values().resize(status.values.size());
  for (std::size_t i = 0; i < status.values.size(); ++i) {
    s.values()[i].key(status.values[i].first);
    s.values()[i].value(status.values[i].second);
  }
  writer_.Write(message_);
  if (health_file_.empty()) return;
  std::string error;
  const bool written = health::WriteRecord(
      health_file_, {static_cast<int>(status.level), time_s, s.message()}, &error);
  if (!written && !health_file_failing_) {
    std::fprintf(stderr, "%s: health file: %s\n", name_.c_str(), error.c_str());
  }
  health_file_failing_ = !written;
}

double WallTime() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double ResidentMegabytes() {
  // statm: total and resident size in pages.
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0.0;
  unsigned long total = 0, resident = 0;
  const int fields = std::fscanf(f, "%lu %lu", &total, &resident);
  std::fclose(f);
  if (fields != 2) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

}  // namespace xhmap::service
