#ifndef XHMAP_DDS_PARTICIPANT_H_
#define XHMAP_DDS_PARTICIPANT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "services/common/dds/checked_type.h"
#include "services/common/dds/endpoint_observer.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/events.h"
#include "services/common/dds/security.h"

namespace xhmap::dds {

// A DDS entity that could not be created; the message says which and why.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  int domain_id = 0;
  // Participant (transport) profile from the XML file: default, localhost,
  // udp, discovery_client; empty: the factory's default participant QoS.
  std::string transport_profile = "localhost";
  // ROS 2 discovery over the profile (see ResolveDiscovery): no other
  // participant is discovered, and no one is announced to.
  bool discovery_off = false;
  // Added to the profile's initial peers: IPv4 addresses or host names, each
  // resolved to its first IPv4 address.
  std::vector<std::string> initial_peers;
  // XML profiles file; empty uses FASTRTPS_DEFAULT_PROFILES_FILE, which Fast
  // DDS also loads by itself.
  std::string profiles_file;
  std::string name = "xhmap";
  // DDS Security (ResolveSecurity); security.enclave is sent as USER_DATA
  // "enclave=<enclave>;", as rmw does: ROS 2 tools read it.
  Security security;
};

// The options for 'configured_transport' and 'security' once the ROS 2
// environment has had its say (ResolveDiscovery, ResolveSecurity); 'domain_id'
// -1 takes env.domain_id. Throws SecurityError as ResolveSecurity does.
ParticipantOptions RosParticipantOptions(const RosEnvironment& env, int domain_id,
                                         const std::string& configured_transport,
                                         const std::string& profiles_file, const std::string& name,
                                         const SecurityConfig& security);

// Loads 'path' into Fast DDS' profile manager once per process. Throws
// DdsError when the file cannot be parsed.
void LoadProfilesFile(const std::string& path);

// Owns a DomainParticipant and the topics created on it. Writers and readers
// borrow it and must be destroyed first.
class Participant {
 public:
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic 'name' of type PubSubType, registering the type (as a
  // CheckedType) and creating the topic on first use. The first use of a
  // type decides its 'shared_bound' (CheckedType), which applies only when
  // the participant shares_memory().
  template <typename PubSubType>
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name, std::uint32_t shared_bound = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(
        new CheckedType<PubSubType>(shares_memory_ ? shared_bound : 0));
    return CreateTopic(name, type);
  }

  // Whether endpoints here may use Fast DDS data sharing: a shared memory
  // transport is configured and DDS Security is off (Fast DDS does not share
  // protected samples).
  bool shares_memory() const { return shares_memory_; }

  // The registered type support of PubSubType (GetTopic registers it).
  template <typename PubSubType>
  CheckedType<PubSubType>& CheckedTypeOf() {
    const PubSubType probe;
    auto* type =
        dynamic_cast<CheckedType<PubSubType>*>(participant_->find_type(probe.getName()).get());
    if (type == nullptr) throw DdsError(std::string("type not registered: ") + probe.getName());
    return *type;
  }

  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  const ParticipantOptions& options() const { return options_; }
  EventCounters& events() { return events_; }
  // Told of every Writer and Reader made or deleted here (the ROS graph); may be null.
  void set_endpoint_observer(EndpointObserver* observer) { observer_ = observer; }
  EndpointObserver* endpoint_observer() const { return observer_; }

 private:
  eprosima::fastdds::dds::Topic* CreateTopic(const std::string& name,
                                             eprosima::fastdds::dds::TypeSupport type);

  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  EventCounters events_;
  EndpointObserver* observer_ = nullptr;
  bool shares_memory_ = false;
};

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_PARTICIPANT_H_
