#ifndef XHMAP_DDS_ENDPOINTS_H_
#define XHMAP_DDS_ENDPOINTS_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "services/common/dds/events.h"
#include "services/common/dds/participant.h"

namespace xhmap::dds {

// What one reader lets a remote writer make it hold.
struct ReaderLimits {
  // Largest serialized sample taken [bytes]; larger ones are dropped and
  // counted as oversized.
  std::uint32_t max_sample_bytes = 16u << 20;
  // Samples kept in the history (KEEP_LAST depth and resource limits);
  // 0 keeps the profile's depth.
  int max_samples = 0;
  // Remote writers matched at once.
  int max_writers = 16;
  // Writers of this host that share memory (Writer's shared_bound) hand
  // samples over through their pool, not a transport (CheckedType's
  // shared_bound, at max_sample_bytes).
  bool share_memory = false;
};

// Default limits with the given size limit.
inline ReaderLimits SampleLimit(std::uint32_t max_sample_bytes) {
  ReaderLimits limits;
  limits.max_sample_bytes = max_sample_bytes;
  return limits;
}

// The serialized size of 'payload_bytes' of sequence data with 'extra_bytes'
// for the rest of the message [bytes], saturated to what a reader limit holds.
std::uint32_t SampleBytes(std::uint64_t payload_bytes, std::uint64_t extra_bytes = 64u << 10);

// Applies 'limits' to a reader's QoS: history depth and resource limits,
// matched writers, and payloads freed once a sample is taken (the
// reallocating pool keeps the largest payload it ever received).
void ApplyLimits(const ReaderLimits& limits, eprosima::fastdds::dds::DataReaderQos& qos);

// A writer of one topic, created from a data_writer profile of the XML file
// ("sensor_data", "default", "map"). Owns its publisher. A 'shared_bound'
// > 0 [bytes] lets readers of this host that share memory take samples from
// the writer's shared pool (CheckedType); samples serialized larger than it
// are refused.
template <typename PubSubType>
class Writer {
 public:
  using Message = typename PubSubType::type;

  Writer(Participant& participant, const std::string& topic, const std::string& qos_profile,
         std::uint32_t shared_bound = 0)
      : participant_(participant), events_(participant.events(), topic) {
    namespace edds = eprosima::fastdds::dds;
    edds::Topic* t = participant.GetTopic<PubSubType>(topic, shared_bound);
    publisher_ = participant.get()->create_publisher(edds::PUBLISHER_QOS_DEFAULT);
    if (publisher_ == nullptr) throw DdsError("cannot create a publisher for '" + topic + "'");
    edds::DataWriterQos qos;
    if (publisher_->get_datawriter_qos_from_profile(qos_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      participant.get()->delete_publisher(publisher_);
      throw DdsError("no data_writer profile '" + qos_profile + "' for topic '" + topic + "'");
    }
    writer_ = publisher_->create_datawriter(t, qos, &events_, edds::StatusMask::all());
    if (writer_ == nullptr) {
      participant.get()->delete_publisher(publisher_);
      throw DdsError("cannot create a writer on '" + topic + "' with profile '" + qos_profile +
                     "'");
    }
    guid_ = writer_->guid();
    if (auto* observer = participant.endpoint_observer()) {
      observer->EndpointAdded(guid_, EndpointKind::kWriter);
    }
  }

  ~Writer() {
    publisher_->delete_contained_entities();
    participant_.get()->delete_publisher(publisher_);
    if (auto* observer = participant_.endpoint_observer()) observer->EndpointRemoved(guid_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // False when DDS refused the sample (it is logged).
  bool Write(const Message& message) {
    if (writer_->write(const_cast<Message*>(&message))) return true;
    Log().Warn("write_failed:" + writer_->get_topic()->get_name(),
               "write on " + writer_->get_topic()->get_name() + " failed");
    return false;
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }

  // Waits until at least 'count' readers are matched; false on timeout.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (matched_readers() < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  Participant& participant_;
  WriterEvents events_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastrtps::rtps::GUID_t guid_;
};

// A reader of one topic, created from a data_reader profile. Samples are
// taken by the owner's thread (Take / Wait), so processing never runs on a
// DDS thread. Bytes that do not deserialize and samples above the limits
// never reach the owner: they are dropped and counted (malformed,
// oversized), and payloads are freed once taken, so a burst of large
// samples is not kept.
template <typename PubSubType>
class Reader {
 public:
  using Message = typename PubSubType::type;

  Reader(Participant& participant, const std::string& topic, const std::string& qos_profile,
         const ReaderLimits& limits = ReaderLimits())
      : participant_(participant), events_(participant.events(), topic) {
    namespace edds = eprosima::fastdds::dds;
    edds::Topic* t =
        participant.GetTopic<PubSubType>(topic, limits.share_memory ? limits.max_sample_bytes : 0);
    type_ = &participant.CheckedTypeOf<PubSubType>();
    type_->AcceptUpTo(limits.max_sample_bytes);
    subscriber_ = participant.get()->create_subscriber(edds::SUBSCRIBER_QOS_DEFAULT);
    if (subscriber_ == nullptr) throw DdsError("cannot create a subscriber for '" + topic + "'");
    edds::DataReaderQos qos;
    if (subscriber_->get_datareader_qos_from_profile(qos_profile, qos) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      participant.get()->delete_subscriber(subscriber_);
      throw DdsError("no data_reader profile '" + qos_profile + "' for topic '" + topic + "'");
    }
    ApplyLimits(limits, qos);
    events_.set_on_data([this] {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++arrivals_;
      }
      cv_.notify_all();
    });
    reader_ = subscriber_->create_datareader(t, qos, &events_, edds::StatusMask::all());
    if (reader_ == nullptr) {
      participant.get()->delete_subscriber(subscriber_);
      throw DdsError("cannot create a reader on '" + topic + "' with profile '" + qos_profile +
                     "'");
    }
    guid_ = reader_->guid();
    if (auto* observer = participant.endpoint_observer()) {
      observer->EndpointAdded(guid_, EndpointKind::kReader);
    }
  }

  ~Reader() {
    subscriber_->delete_contained_entities();
    participant_.get()->delete_subscriber(subscriber_);
    if (auto* observer = participant_.endpoint_observer()) observer->EndpointRemoved(guid_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the oldest unread sample into 'out' (reusing its buffers); false
  // if none is waiting. Samples without data (disposals) are skipped.
  bool Take(Message& out, eprosima::fastdds::dds::SampleInfo* info = nullptr) {
    eprosima::fastdds::dds::SampleInfo local;
    eprosima::fastdds::dds::SampleInfo& i = info ? *info : local;
    while (reader_->take_next_sample(&out, &i) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (i.valid_data) return true;
    }
    return false;
  }

  // Blocks until data arrives or 'timeout' passes; true if data may be
  // waiting. Spurious true is harmless: Take() then returns false.
  bool Wait(std::chrono::milliseconds timeout) {
    // The DDS thread calls the data callback holding the reader's own lock,
    // and the callback takes mutex_; so the reader is never asked anything
    // while mutex_ is held (that order inversion deadlocked). Arrivals
    // after 'seen' is read still end the wait.
    std::uint64_t seen = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      seen = arrivals_;
    }
    if (reader_->get_unread_count() > 0) return true;
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return arrivals_ != seen; });
  }

  // Wakes a thread blocked in Wait (used to stop).
  void Interrupt() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++arrivals_;
    }
    cv_.notify_all();
  }

  // Samples dropped by this reader's type support (shared with other
  // readers of the type on the participant).
  std::uint64_t malformed() const { return type_->counters().malformed.load(); }
  std::uint64_t oversized() const { return type_->counters().oversized.load(); }
  std::uint32_t max_sample_bytes() const { return type_->max_bytes(); }

  int matched_writers() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }

  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  Participant& participant_;
  ReaderEvents events_;
  CheckedType<PubSubType>* type_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastrtps::rtps::GUID_t guid_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t arrivals_ = 0;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_ENDPOINTS_H_
