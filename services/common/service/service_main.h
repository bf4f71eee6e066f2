#ifndef XHMAP_SERVICE_SERVICE_MAIN_H_
#define XHMAP_SERVICE_SERVICE_MAIN_H_

#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "services/common/config/dictionary.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/shm_cleanup.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"
#include "services/common/service/service_options.h"

namespace xhmap::service {

// What differs between the services' main() functions.
struct ServiceMainSpec {
  const char* name;                    // program name for messages
  const char* description;             // what --help says before the options
  const char* default_config;          // --config default
  std::vector<ExtraFlag> extra_flags;  // e.g. {"--calibrate", "..."}
  const char* enclave = "/";           // dds.security.enclave default
};

// The main() every service shares: SIGINT/SIGTERM become a stop request,
// the command line and the configuration file are read ('read_options'
// takes the file's root and the command line and returns the service's
// options; the dds: section and unknown keys are handled here), --profiles
// and --domain override the dds: section, then 'run' serves.
// Exit status: 0 after --help or a clean stop, 2 on bad arguments,
// configuration (the message names the key), ROS_DOMAIN_ID or a keystore
// that cannot be used under ROS_SECURITY_STRATEGY=Enforce, otherwise what 'run' returns,
// or 1 when it throws.
// The body of ServiceMain.
template <typename ReadOptions, typename Run>
int ServeWithStop(int argc, char** argv, const ServiceMainSpec& spec, ReadOptions& read_options,
                  Run& run) {
  dds::StopSignal stop;
  CommandLine cli;
  DdsOptions dds;
  dds.security.enclave = spec.enclave;
  // Filled once the configuration is read (optional: GCC 12 at -O3 takes a
  // value-initialised options struct holding vectors for uninitialised).
  std::optional<decltype(read_options(std::declval<const config::Dictionary&>(), cli))> options;
  CLI::App app(spec.description, spec.name);
  AddServiceOptions(app, spec.default_config, spec.extra_flags, &cli);
  if (const auto status = program::ParseCommandLine(app, argc, argv)) return *status;
  try {
    const auto config = config::Dictionary::LoadFile(cli.config_path);
    if (const auto d = config.GetOptionalDictionary("dds")) dds = CreateDdsOptions(*d, dds);
    options.emplace(read_options(config, cli));
    config.CheckAllKeysUsed();
    // A bad ROS_DOMAIN_ID or an unusable keystore is bad configuration too;
    // what rcl only warns about is said once here (the participant tells
    // why a Permissive one runs without security).
    const dds::RosEnvironment env = dds::ReadRosEnvironment();
    dds::ResolveSecurity(env.security, dds.security);
    for (const std::string& warning : env.warnings) {
      std::cerr << spec.name << ": warning: " << warning << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": " << e.what() << "\n";
    return program::kExitUsage;
  }
  if (!cli.profiles_file.empty()) dds.profiles_file = cli.profiles_file;
  if (cli.domain_id >= 0) dds.domain_id = cli.domain_id;
  int status = 1;
  try {
    dds::RemoveStaleSharedMemory();  // what killed participants left in /dev/shm
    status = run(dds, *options, cli, stop);
  } catch (const std::exception& e) {
    std::cerr << spec.name << ": " << e.what() << "\n";
  }
  // Again with this participant gone: a port a killed writer stays counted
  // in outlives its last user, and this process may have been that user.
  dds::RemoveStaleSharedMemory();
  return status;
}

// Anything else that escapes (an exception that is not a std::exception,
// out of memory before the first try, a signal thread that cannot start)
// also ends with a message and status 1.
template <typename ReadOptions, typename Run>
int ServiceMain(int argc, char** argv, const ServiceMainSpec& spec, ReadOptions read_options,
                Run run) {
  return program::GuardedMain(spec.name, 1,
                              [&] { return ServeWithStop(argc, argv, spec, read_options, run); });
}

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_SERVICE_MAIN_H_
