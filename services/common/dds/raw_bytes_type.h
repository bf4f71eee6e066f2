#ifndef XHMAP_DDS_RAW_BYTES_TYPE_H_
#define XHMAP_DDS_RAW_BYTES_TYPE_H_

#include <atomic>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <chrono>
#include <thread>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "services/common/dds/participant.h"

namespace xhmap::dds {

// A sample that is already serialized (encapsulation included).
struct RawSample {
  std::vector<std::uint8_t> bytes;
};

// Type support that puts a RawSample's bytes on the wire as they are, under
// any type name: what test tools need to send what no conforming writer
// would (bad bool bytes, truncated sequences, ...). Matches readers of the
// real type by name.
//
// Readers of raw bytes (RawReader) give a size limit: a larger sample is
// dropped before it is copied, and counted.
class RawBytesType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawBytesType(const std::string& type_name,
                        std::uint32_t max_bytes = std::numeric_limits<std::uint32_t>::max())
      : max_bytes_(max_bytes) {
    setName(type_name.c_str());
    m_typeSize = 4096;  // a first reservation; larger samples reallocate
    m_isGetKeyDefined = false;
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (bytes.size() > payload->max_size) return false;
    if (!bytes.empty()) std::memcpy(payload->data, bytes.data(), bytes.size());
    payload->length = static_cast<std::uint32_t>(bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& bytes = static_cast<RawSample*>(data)->bytes;
    if (payload->length > max_bytes_) {
      oversized_.fetch_add(1, std::memory_order_relaxed);
      bytes.clear();
      return false;  // Fast DDS drops the sample
    }
    bytes.assign(payload->data, payload->data + payload->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return
        [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }

  // Samples dropped for being larger than the limit.
  std::uint64_t oversized() const { return oversized_.load(); }

 private:
  const std::uint32_t max_bytes_;
  std::atomic<std::uint64_t> oversized_{0};
};

// The bytes the generated type support puts on the wire for 'message'.
template <typename PubSubType>
std::vector<std::uint8_t> SerializeToBytes(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// The raw type 'type_name' on 'participant' (registered here with the size
// limit 'max_bytes' unless it already is: raw endpoints of one type on one
// participant share its type support) and a new topic 'topic' of it, which
// the caller deletes. Throws DdsError, also when the type is registered as
// a typed one.
inline std::pair<RawBytesType*, eprosima::fastdds::dds::Topic*> CreateRawTopic(
    Participant& participant, const std::string& topic, const std::string& type_name,
    std::uint32_t max_bytes = std::numeric_limits<std::uint32_t>::max()) {
  namespace edds = eprosima::fastdds::dds;
  auto* p = participant.get();
  const edds::TypeSupport registered = p->find_type(type_name);
  RawBytesType* type = nullptr;
  if (!registered.empty()) {
    type = dynamic_cast<RawBytesType*>(registered.get());
    if (type == nullptr) {
      throw DdsError("type " + type_name + " is registered as a typed one; topic '" + topic +
                     "' needs a participant of its own");
    }
  } else {
    type = new RawBytesType(type_name, max_bytes);
    edds::TypeSupport support(type);
    if (support.register_type(p) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register raw type " + type_name);
    }
  }
  edds::Topic* t = p->create_topic(topic, type_name, edds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create raw topic '" + topic + "'");
  return {type, t};
}

// A writer of RawSamples on 'topic' under 'type_name', from a data_writer
// profile. Its participant must not have the topic already (use a
// participant of its own).
class RawWriter {
 public:
  RawWriter(Participant& participant, const std::string& topic, const std::string& type_name,
            const std::string& qos_profile)
      : participant_(participant) {
    namespace edds = eprosima::fastdds::dds;
    using eprosima::fastrtps::types::ReturnCode_t;
    auto* p = participant.get();
    topic_ = CreateRawTopic(participant, topic, type_name).second;
    publisher_ = p->create_publisher(edds::PUBLISHER_QOS_DEFAULT);
    edds::DataWriterQos qos;
    if (publisher_ == nullptr ||
        publisher_->get_datawriter_qos_from_profile(qos_profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("no data_writer profile '" + qos_profile + "'");
    }
    writer_ = publisher_->create_datawriter(topic_, qos);
    if (writer_ == nullptr) throw DdsError("cannot create a raw writer on '" + topic + "'");
  }
  ~RawWriter() {
    publisher_->delete_contained_entities();
    participant_.get()->delete_publisher(publisher_);
    participant_.get()->delete_topic(topic_);
  }
  RawWriter(const RawWriter&) = delete;
  RawWriter& operator=(const RawWriter&) = delete;

  bool Write(const std::vector<std::uint8_t>& bytes) {
    RawSample sample{bytes};
    return writer_->write(&sample);
  }

  // Waits until at least 'count' readers are matched; false on timeout.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    while (writer_->get_publication_matched_status(status), status.current_count < count) {
      if (std::chrono::steady_clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

 private:
  Participant& participant_;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_RAW_BYTES_TYPE_H_
