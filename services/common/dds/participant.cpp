#include "services/common/dds/participant.h"

#include <fastrtps/types/TypesBase.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;

void LoadProfilesFile(const std::string& path) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (path.empty() || path == loaded) return;
  if (edds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load QoS profiles file '" + path + "'");
  }
  loaded = path;
}

Participant::Participant(const ParticipantOptions& options) : options_(options) {
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw DdsError("domain id " + std::to_string(options.domain_id) +
                   " out of range (0..232 keep RTPS ports valid)");
  }
  auto* factory = edds::DomainParticipantFactory::get_instance();
  if (options.profiles_file.empty()) {
    // Fast DDS reads FASTRTPS_DEFAULT_PROFILES_FILE only when it creates its
    // first entity; profile look-ups before that need it loaded now.
    factory->load_profiles();
  } else {
    LoadProfilesFile(options.profiles_file);
  }
  edds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.transport_profile, qos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw DdsError(
        "no participant profile '" + options.transport_profile + "' in the QoS profiles (file: " +
        (options.profiles_file.empty() ? "FASTRTPS_DEFAULT_PROFILES_FILE" : options.profiles_file) +
        ")");
  }
  qos.name(options.name);
  const std::string user_data = "enclave=" + options.enclave + ";";
  qos.user_data().data_vec({user_data.begin(), user_data.end()});
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create a participant on domain " + std::to_string(options.domain_id) +
                   " with profile '" + options.transport_profile + "'");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  edds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

edds::Topic* Participant::CreateTopic(const std::string& name, edds::TypeSupport type) {
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type_name);
  }
  edds::Topic* topic = participant_->create_topic(name, type_name, edds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw DdsError("cannot create topic '" + name + "' of type " + type_name);
  }
  topics_[name] = topic;
  return topic;
}

}  // namespace xhmap::dds
