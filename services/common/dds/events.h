#ifndef XHMAP_DDS_EVENTS_H_
#define XHMAP_DDS_EVENTS_H_

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <unordered_map>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

namespace xhmap::dds {

// Counts of the DDS status events a service reports on its diagnostics.
struct EventCounters {
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> samples_lost{0};
  std::atomic<std::uint64_t> samples_rejected{0};
  std::atomic<std::uint64_t> liveliness_lost{0};     // a writer of ours missed its lease
  std::atomic<std::uint64_t> liveliness_changed{0};  // a remote writer came or went
  std::atomic<std::uint64_t> deadline_missed{0};
};

// Prints 'message' to 'out' at most once per 'interval' for each 'kind',
// with the number of repeats suppressed in between. Kinds beyond the first
// kMaxKinds share one limit (kinds can come from remote input, so their
// number must not grow the log without bound). Thread-safe.
class RateLimitedLog {
 public:
  static constexpr std::size_t kMaxKinds = 256;

  explicit RateLimitedLog(std::chrono::milliseconds interval = std::chrono::seconds(5),
                          std::ostream* out = nullptr);
  void Warn(const std::string& kind, const std::string& message);

 private:
  struct Slot {
    std::chrono::steady_clock::time_point last;
    std::uint64_t suppressed = 0;
    bool used = false;
  };
  std::chrono::milliseconds interval_;
  std::ostream* out_;  // null: std::cerr
  std::mutex mutex_;
  std::unordered_map<std::string, Slot> slots_;
  Slot overflow_;
};

// Shared by all services: the process-wide rate-limited warning log.
RateLimitedLog& Log();

// Listener for writers: counts incompatible QoS, lost liveliness and missed
// deadlines, and logs each kind with rate limiting.
class WriterEvents : public eprosima::fastdds::dds::DataWriterListener {
 public:
  WriterEvents(EventCounters& counters, std::string topic);
  void on_offered_incompatible_qos(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedIncompatibleQosStatus& status) override;
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter* writer,
                          const eprosima::fastdds::dds::LivelinessLostStatus& status) override;
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter* writer,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus& status) override;

 private:
  EventCounters& counters_;
  std::string topic_;
};

// Listener for readers: as WriterEvents, plus lost and rejected samples and
// liveliness changes; forwards data-available to a callback.
class ReaderEvents : public eprosima::fastdds::dds::DataReaderListener {
 public:
  ReaderEvents(EventCounters& counters, std::string topic);
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override;
  void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override;
  void on_liveliness_changed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::LivelinessChangedStatus& status) override;
  void on_requested_deadline_missed(
      eprosima::fastdds::dds::DataReader* reader,
      const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& status) override;
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  // Called from the DDS thread whenever data arrives.
  void set_on_data(std::function<void()> f) { on_data_ = std::move(f); }

 private:
  EventCounters& counters_;
  std::string topic_;
  std::function<void()> on_data_;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_EVENTS_H_
