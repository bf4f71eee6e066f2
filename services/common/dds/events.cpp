#include "services/common/dds/events.h"

#include <iostream>

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;

RateLimitedLog::RateLimitedLog(std::chrono::milliseconds interval, std::ostream* out)
    : interval_(interval), out_(out) {}

void RateLimitedLog::Warn(const std::string& kind, const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  auto it = slots_.find(kind);
  if (it == slots_.end() && slots_.size() < kMaxKinds) it = slots_.emplace(kind, Slot()).first;
  Slot& slot = it != slots_.end() ? it->second : overflow_;
  if (slot.used && now - slot.last < interval_) {
    ++slot.suppressed;
    return;
  }
  std::ostream& out = out_ != nullptr ? *out_ : std::cerr;
  out << "warning: " << message;
  if (slot.suppressed > 0) out << " (" << slot.suppressed << " similar suppressed)";
  out << std::endl;
  slot.used = true;
  slot.last = now;
  slot.suppressed = 0;
}

RateLimitedLog& Log() {
  static RateLimitedLog log;
  return log;
}

WriterEvents::WriterEvents(EventCounters& counters, std::string topic)
    : counters_(counters), topic_(std::move(topic)) {}

void WriterEvents::on_offered_incompatible_qos(edds::DataWriter*,
                                               const edds::OfferedIncompatibleQosStatus& status) {
  counters_.incompatible_qos += 1;
  Log().Warn("incompatible_qos:" + topic_, "writer on " + topic_ +
                                               ": a reader requests incompatible QoS (policy id " +
                                               std::to_string(status.last_policy_id) + ")");
}

void WriterEvents::on_liveliness_lost(edds::DataWriter*, const edds::LivelinessLostStatus&) {
  counters_.liveliness_lost += 1;
  Log().Warn("liveliness_lost:" + topic_, "writer on " + topic_ + ": liveliness lost");
}

void WriterEvents::on_offered_deadline_missed(edds::DataWriter*,
                                              const edds::OfferedDeadlineMissedStatus&) {
  counters_.deadline_missed += 1;
}

ReaderEvents::ReaderEvents(EventCounters& counters, std::string topic)
    : counters_(counters), topic_(std::move(topic)) {}

void ReaderEvents::on_requested_incompatible_qos(
    edds::DataReader*, const edds::RequestedIncompatibleQosStatus& status) {
  counters_.incompatible_qos += 1;
  Log().Warn("incompatible_qos:" + topic_, "reader on " + topic_ +
                                               ": a writer offers incompatible QoS (policy id " +
                                               std::to_string(status.last_policy_id) + ")");
}

void ReaderEvents::on_sample_lost(edds::DataReader*, const edds::SampleLostStatus& status) {
  counters_.samples_lost += static_cast<std::uint64_t>(status.total_count_change);
  Log().Warn(
      "sample_lost:" + topic_,
      "reader on " + topic_ + ": " + std::to_string(status.total_count_change) + " sample(s) lost");
}

void ReaderEvents::on_sample_rejected(edds::DataReader*, const edds::SampleRejectedStatus& status) {
  counters_.samples_rejected += static_cast<std::uint64_t>(status.total_count_change);
  Log().Warn("sample_rejected:" + topic_, "reader on " + topic_ + ": sample(s) rejected");
}

void ReaderEvents::on_liveliness_changed(edds::DataReader*,
                                         const edds::LivelinessChangedStatus& status) {
  counters_.liveliness_changed += 1;
  if (status.not_alive_count_change > 0) {
    Log().Warn("liveliness_changed:" + topic_,
               "reader on " + topic_ + ": a writer is no longer alive");
  }
}

void ReaderEvents::on_requested_deadline_missed(edds::DataReader*,
                                                const edds::RequestedDeadlineMissedStatus&) {
  counters_.deadline_missed += 1;
}

void ReaderEvents::on_data_available(edds::DataReader*) {
  if (on_data_) on_data_();
}

}  // namespace xhmap::dds
