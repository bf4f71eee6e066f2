#include "services/common/dds/raw_reader.h"

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawReader::RawReader(Participant& participant, const std::string& topic,
                     const std::string& type_name, const std::string& qos_profile,
                     const ReaderLimits& limits, std::function<void()> on_data)
    : participant_(participant), topic_name_(topic), events_(participant.events(), topic) {
  auto* p = participant.get();
  const edds::TypeSupport registered = p->find_type(type_name);
  if (!registered.empty()) {
    // Readers of one type on one participant share its type support, and
    // so the size limit of the first.
    type_ = dynamic_cast<RawBytesType*>(registered.get());
    if (type_ == nullptr) {
      throw DdsError("type " + type_name + " is registered as a typed one; topic '" + topic +
                     "' needs a participant of its own");
    }
  } else {
    type_ = new RawBytesType(type_name, limits.max_sample_bytes);
    edds::TypeSupport type(type_);
    if (type.register_type(p) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register raw type " + type_name);
    }
  }
  topic_ = p->create_topic(topic, type_name, edds::TOPIC_QOS_DEFAULT);
  if (topic_ == nullptr) throw DdsError("cannot create raw topic '" + topic + "'");
  subscriber_ = p->create_subscriber(edds::SUBSCRIBER_QOS_DEFAULT);
  edds::DataReaderQos qos;
  if (subscriber_ == nullptr ||
      subscriber_->get_datareader_qos_from_profile(qos_profile, qos) != ReturnCode_t::RETCODE_OK) {
    if (subscriber_ != nullptr) p->delete_subscriber(subscriber_);
    p->delete_topic(topic_);
    throw DdsError("no data_reader profile '" + qos_profile + "' for topic '" + topic + "'");
  }
  ApplyLimits(limits, qos);
  if (on_data) events_.set_on_data(std::move(on_data));
  reader_ = subscriber_->create_datareader(topic_, qos, &events_, edds::StatusMask::all());
  if (reader_ == nullptr) {
    p->delete_subscriber(subscriber_);
    p->delete_topic(topic_);
    throw DdsError("cannot create a raw reader on '" + topic + "' with profile '" + qos_profile +
                   "'");
  }
  guid_ = reader_->guid();
  if (auto* observer = participant.endpoint_observer()) {
    observer->EndpointAdded(guid_, EndpointKind::kReader);
  }
}

RawReader::~RawReader() {
  subscriber_->delete_contained_entities();
  participant_.get()->delete_subscriber(subscriber_);
  participant_.get()->delete_topic(topic_);
  if (auto* observer = participant_.endpoint_observer()) observer->EndpointRemoved(guid_);
}

bool RawReader::Take(RawSample& out, edds::SampleInfo& info) {
  while (reader_->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) return true;
  }
  return false;
}

int RawReader::matched_writers() const {
  edds::SubscriptionMatchedStatus status;
  reader_->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace xhmap::dds
