#ifndef XHMAP_SERVICE_SERVICE_OPTIONS_H_
#define XHMAP_SERVICE_SERVICE_OPTIONS_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/common/dds/participant.h"

namespace xhmap::service {

// The 'dds:' section every service configuration has:
//   dds:
//     transport: localhost      # participant profile: default | localhost | udp | discovery_client
//     namespace: ""             # inserted after rt/ in every topic name
//     profiles_file: ""         # empty: FASTRTPS_DEFAULT_PROFILES_FILE
//     domain_id: -1             # -1: ROS_DOMAIN_ID (0 when unset)
struct DdsOptions {
  std::string transport = "localhost";
  std::string ros_namespace;
  std::string profiles_file;
  int domain_id = -1;
};

DdsOptions CreateDdsOptions(const config::Dictionary& dds);

// Participant options after the ROS 2 environment has had its say:
// ROS_DOMAIN_ID when domain_id is -1, ROS_LOCALHOST_ONLY=1 forces localhost.
dds::ParticipantOptions ResolveParticipantOptions(const DdsOptions& options,
                                                  const std::string& name);

// What main() of every service parses before anything else.
struct CommandLine {
  std::string config_path;
  std::string profiles_file;  // --profiles overrides dds.profiles_file
  int domain_id = -1;         // --domain overrides dds.domain_id
  bool help = false;
  std::string extra;    // service-specific flag seen (e.g. "--calibrate")
  int extra_count = 0;  // its numeric argument, if any
};

// Parses '--config FILE [--profiles FILE] [--domain N] [--help]' plus the
// flags in 'extra_flags' (each may take one integer). Throws
// std::invalid_argument with a message for the user.
CommandLine ParseCommandLine(int argc, char** argv, const std::string& default_config,
                             const std::vector<std::string>& extra_flags = {});

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_SERVICE_OPTIONS_H_
