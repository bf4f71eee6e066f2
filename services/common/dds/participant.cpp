#include "services/common/dds/participant.h"

#include <ctime>
#include <iostream>

#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/types/TypesBase.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "services/common/dds/keystore_check.h"
#include "services/common/dds/socket_buffers.h"

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The first IPv4 address of 'peer' (an address or a host name).
rtps::Locator_t PeerLocator(const std::string& peer) {
  const auto addresses = rtps::IPLocator::resolveNameDNS(peer);
  if (addresses.first.empty()) {
    throw DdsError("initial peer '" + peer + "' (ROS_STATIC_PEERS) has no IPv4 address");
  }
  rtps::Locator_t locator;
  rtps::IPLocator::setIPv4(locator, *addresses.first.begin());
  return locator;
}

// What rmw_fastrtps does to the participant QoS for the discovery range,
// over the profile's QoS.
void ApplyDiscovery(const ParticipantOptions& options, edds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (options.discovery_off) {
    // Room for this participant alone: every remote one is ignored.
    qos.allocation().participants.initial = 1;
    qos.allocation().participants.maximum = 1;
    qos.allocation().participants.increment = 0;
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.initialPeersList.clear();  // with no multicast either: announce to no one
    // A unicast locator keeps Fast DDS from adding its default multicast one.
    if (builtin.metatrafficUnicastLocatorList.empty()) {
      builtin.metatrafficUnicastLocatorList.push_back(rtps::Locator_t());
    }
  }
  // A locator without a port stands for the well-known ports of the first
  // maxInitialPeersRange participants at that address.
  for (const std::string& peer : options.initial_peers) {
    builtin.initialPeersList.push_back(PeerLocator(peer));
  }
}

// The security plugins' properties, and once per participant the reasons a
// Permissive participant runs without them.
void ApplySecurity(const Security& security, edds::DomainParticipantQos& qos) {
  for (const std::string& warning : security.warnings) {
    std::cerr << "xhmap: warning: security: " << warning << std::endl;
  }
  if (!security.enabled) return;
  for (const auto& [name, value] : security.properties) {
    qos.properties().properties().emplace_back(name, value);
  }
}

}  // namespace

ParticipantOptions RosParticipantOptions(const RosEnvironment& env, int domain_id,
                                         const std::string& configured_transport,
                                         const std::string& profiles_file, const std::string& name,
                                         const SecurityConfig& security) {
  const Discovery discovery = ResolveDiscovery(env, configured_transport);
  ParticipantOptions p;
  p.domain_id = domain_id >= 0 ? domain_id : env.domain_id;
  p.transport_profile = discovery.transport_profile;
  p.discovery_off = discovery.off;
  p.initial_peers = discovery.initial_peers;
  p.profiles_file = profiles_file;
  p.name = name;
  p.security = ResolveSecurity(env.security, security);
  return p;
}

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

namespace {

// Once per process: the kernel limit is the same for every participant.
void WarnOfSmallReceiveBuffers(const edds::DomainParticipantQos& qos) {
  static std::once_flag once;
  const std::uint32_t requested = RequestedReceiveBuffer(qos);
  if (requested == 0) return;
  std::call_once(once, [requested] {
    const auto limit = ReadReceiveBufferLimit(kReceiveBufferLimitFile);
    if (!limit) return;
    const std::string warning = ReceiveBufferWarning(requested, *limit);
    if (!warning.empty()) Log().Warn("socket_buffers", warning);
  });
}

// True when 'qos' gives the participant a shared memory transport.
bool HasSharedMemory(const edds::DomainParticipantQos& qos) {
  if (qos.transport().use_builtin_transports) return true;  // UDPv4 and SHM
  for (const auto& descriptor : qos.transport().user_transports) {
    if (dynamic_cast<const eprosima::fastdds::rtps::SharedMemTransportDescriptor*>(
            descriptor.get()) != nullptr) {
      return true;
    }
  }
  return false;
}

}  // namespace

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
  edds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!options.transport_profile.empty() &&
      factory->get_participant_qos_from_profile(options.transport_profile, qos) !=
          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw DdsError(
        "no participant profile '" + options.transport_profile + "' in the QoS profiles (file: " +
        (options.profiles_file.empty() ? "FASTRTPS_DEFAULT_PROFILES_FILE" : options.profiles_file) +
        ")");
  }
  ApplyDiscovery(options, qos);
  qos.name(options.name);
  const std::string user_data = "enclave=" + options.security.enclave + ";";
  qos.user_data().data_vec({user_data.begin(), user_data.end()});
  ApplySecurity(options.security, qos);
  WarnOfSmallReceiveBuffers(qos);
  shares_memory_ = !options.security.enabled && HasSharedMemory(qos);
  participant_ = factory->create_participant(options.domain_id, qos);
  if (participant_ == nullptr) {
    std::string why;
    if (options.security.enabled) {
      why = " and " + DescribeSecurity(options.security) +
            " (Fast DDS refused its certificates, governance or permissions";
      const auto problems = CheckEnclaveFiles(options.security.enclave_dir, std::time(nullptr));
      for (const std::string& problem : problems) why += ": " + problem;
      why += problems.empty() ? "; its log may say why)" : ")";
    }
    throw DdsError("cannot create a participant on domain " + std::to_string(options.domain_id) +
                   " with profile '" + options.transport_profile + "'" +
                   (options.discovery_off ? " and discovery off" : "") + why);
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
