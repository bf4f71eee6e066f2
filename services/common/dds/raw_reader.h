#ifndef XHMAP_DDS_RAW_READER_H_
#define XHMAP_DDS_RAW_READER_H_

#include <cstdint>
#include <functional>
#include <string>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "services/common/dds/endpoints.h"
#include "services/common/dds/events.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/raw_bytes_type.h"

namespace xhmap::dds {

// A reader that takes each sample of 'topic' as the serialized bytes that
// arrived (encapsulation included), never deserialized: what a recorder
// stores. It announces 'type_name', which must be the writers' type name
// for them to match, and reads with a data_reader profile and 'limits'
// (samples above limits.max_sample_bytes are dropped before they are
// copied, and counted). Its participant must not have the topic already,
// nor the type as a typed one.
class RawReader {
 public:
  // 'on_data' is called on a DDS thread when data arrives; it must not
  // call into this reader.
  RawReader(Participant& participant, const std::string& topic, const std::string& type_name,
            const std::string& qos_profile, const ReaderLimits& limits,
            std::function<void()> on_data = {});
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  // Takes the oldest unread sample's bytes into 'out' (reusing its buffer)
  // and its sample info; false if none is waiting.
  bool Take(RawSample& out, eprosima::fastdds::dds::SampleInfo& info);

  std::uint64_t oversized() const { return type_->oversized(); }
  int matched_writers() const;
  const std::string& topic() const { return topic_name_; }

 private:
  Participant& participant_;
  std::string topic_name_;
  ReaderEvents events_;
  RawBytesType* type_ = nullptr;  // owned by the participant's type registry
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastrtps::rtps::GUID_t guid_;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_RAW_READER_H_
