#include "services/common/dds/raw_reader.h"

#include <tuple>

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

RawReader::RawReader(Participant& participant, const std::string& topic,
                     const std::string& type_name, const std::string& qos_profile,
                     const ReaderLimits& limits, std::function<void()> on_data)
    : participant_(participant), topic_name_(topic), events_(participant.events(), topic) {
  auto* p = participant.get();
  std::tie(type_, topic_) = CreateRawTopic(participant, topic, type_name, limits.max_sample_bytes);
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
