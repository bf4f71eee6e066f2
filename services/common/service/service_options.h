#ifndef XHMAP_SERVICE_SERVICE_OPTIONS_H_
#define XHMAP_SERVICE_SERVICE_OPTIONS_H_

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "services/common/config/dictionary.h"
#include "services/common/dds/participant.h"

namespace xhmap::service {

// The 'dds:' section every service configuration has:
//   dds:
//     transport: default        # participant profile: default | localhost | udp | discovery_client
//     namespace: ""             # inserted after rt/ in every topic name
//     profiles_file: ""         # empty: FASTRTPS_DEFAULT_PROFILES_FILE
//     domain_id: -1             # -1: ROS_DOMAIN_ID (0 when unset)
//     security:                 # DDS Security, on with ROS_SECURITY_ENABLE=true
//       enclave: /xhmap/camera  # default: the service's own
//       keystore: ""            # used when ROS_SECURITY_KEYSTORE is empty
struct DdsOptions {
  std::string transport = dds::kDefaultTransport;
  std::string ros_namespace;
  std::string profiles_file;
  int domain_id = -1;
  dds::SecurityConfig security;
};

// The section over 'defaults' (keys it does not have keep their value).
DdsOptions CreateDdsOptions(const config::Dictionary& dds, DdsOptions defaults = DdsOptions());

// Participant options after the ROS 2 environment has had its say
// (dds::ReadRosEnvironment, dds::ResolveDiscovery): ROS_DOMAIN_ID when
// domain_id is -1; ROS_LOCALHOST_ONLY=1 and a range other than SUBNET
// replace 'transport', ROS_STATIC_PEERS add to it; ROS_SECURITY_* with
// 'security' make its DDS Security (dds::ResolveSecurity). Throws
// std::invalid_argument for a bad ROS_DOMAIN_ID or an unusable keystore
// under Enforce (dds::SecurityError).
dds::ParticipantOptions ResolveParticipantOptions(const DdsOptions& options,
                                                  const std::string& name);

// A service's own flag with an optional count, e.g. "--calibrate [N]".
struct ExtraFlag {
  std::string name;         // "--calibrate"
  std::string description;  // for --help
};

// What main() of every service parses before anything else.
struct CommandLine {
  std::string config_path;
  std::string profiles_file;  // --profiles overrides dds.profiles_file
  int domain_id = -1;         // --domain overrides dds.domain_id
  std::string extra;          // service-specific flag seen (e.g. "--calibrate")
  int extra_count = 0;        // its count, 0 when it had none
};

// Adds '--config FILE' (default 'default_config'), '--profiles FILE',
// '--domain N' and the 'extra_flags' (each with an optional count >= 1) to
// 'app'; parsing it fills 'cli', which must outlive 'app'.
void AddServiceOptions(CLI::App& app, const std::string& default_config,
                       const std::vector<ExtraFlag>& extra_flags, CommandLine* cli);

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_SERVICE_OPTIONS_H_
