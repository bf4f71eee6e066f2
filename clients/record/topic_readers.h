#ifndef XHMAP_RECORD_TOPIC_READERS_H_
#define XHMAP_RECORD_TOPIC_READERS_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "clients/record/recorded_topics.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/raw_reader.h"

namespace xhmap::record {

// One raw reader per topic (the bytes that arrived, CDR with its
// encapsulation header, read with the writers' QoS profile and the topic's
// size limit), taken on the owner's thread, never on a DDS thread: what
// xhmap-record writes into a file and xhmap-foxglove sends to its clients.
class TopicReaders {
 public:
  // One taken sample: the index of its topic in the constructor's list, its
  // bytes, its reception time and its writer's source time [ns since the
  // epoch] (each the other, or now, when Fast DDS did not fill it in).
  using Sink = std::function<void(std::size_t topic, const dds::RawSample& sample,
                                  std::uint64_t received_ns, std::uint64_t sent_ns)>;

  // Throws dds::DdsError.
  TopicReaders(dds::Participant& participant, const std::vector<RecordedTopic>& topics);
  ~TopicReaders();
  TopicReaders(const TopicReaders&) = delete;
  TopicReaders& operator=(const TopicReaders&) = delete;

  // Waits up to 'timeout' for data (not when the last Poll left samples),
  // then gives the samples waiting to 'sink', at most a topic's history
  // depth of each topic; returns how many. Throws what 'sink' throws.
  std::size_t Poll(std::chrono::milliseconds timeout, const Sink& sink);
  // Wakes a Poll that waits (to stop).
  void Interrupt();

  // Samples dropped for being over their topic's size limit.
  std::uint64_t oversized() const;
  const std::vector<RecordedTopic>& topics() const { return topics_; }

 private:
  void Notify();

  std::vector<RecordedTopic> topics_;
  std::vector<std::unique_ptr<dds::RawReader>> readers_;
  dds::RawSample sample_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t arrivals_ = 0;
  std::uint64_t handled_ = 0;  // arrivals_ when Poll last took samples
  bool left_over_ = false;     // the last Poll stopped at a topic's bound (owner thread only)
};

// Says "<program>: N samples over their topic's size limit were dropped" on
// standard error when 'oversized' is not 0.
void ReportOversized(const char* program, std::uint64_t oversized);

}  // namespace xhmap::record

#endif  // XHMAP_RECORD_TOPIC_READERS_H_
