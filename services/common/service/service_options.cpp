#include "services/common/service/service_options.h"

#include <utility>

#include "services/common/dds/environment.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/program/command_line.h"

namespace xhmap::service {

DdsOptions CreateDdsOptions(const config::Dictionary& dds, DdsOptions defaults) {
  DdsOptions o = std::move(defaults);
  o.transport = dds.GetChoice("transport", o.transport, program::TransportProfiles());
  o.ros_namespace = dds.GetString("namespace", o.ros_namespace);
  // Refused here, with the key named, rather than when the node is made.
  try {
    dds::CheckNodeName(dds::NodeNamespace(o.ros_namespace), "obstacles");
  } catch (const dds::DdsError& e) {
    throw dds.Error("namespace", e.what());
  }
  o.profiles_file = dds.GetString("profiles_file", o.profiles_file);
  o.domain_id = dds.GetInt("domain_id", o.domain_id, {-1, 232});
  if (const auto security = dds.GetOptionalDictionary("security")) {
    o.security.enclave = security->GetString("enclave", o.security.enclave);
    o.security.keystore = security->GetString("keystore", o.security.keystore);
  }
  return o;
}

dds::ParticipantOptions ResolveParticipantOptions(const DdsOptions& options,
                                                  const std::string& name) {
  return dds::RosParticipantOptions(dds::ReadRosEnvironment(), options.domain_id, options.transport,
                                    options.profiles_file, name, options.security);
}

void AddServiceOptions(CLI::App& app, const std::string& default_config,
                       const std::vector<ExtraFlag>& extra_flags, CommandLine* cli) {
  cli->config_path = default_config;
  app.add_option("--config", cli->config_path, "service configuration file (YAML)")
      ->capture_default_str();
  program::AddProfilesOption(app, &cli->profiles_file);
  program::AddDomainOption(app, &cli->domain_id, "dds.domain_id, else ROS_DOMAIN_ID");
  for (const ExtraFlag& flag : extra_flags) {
    // Given without a count, the flag's value converts to 0.
    app.add_option_function<int>(
           flag.name,
           [cli, name = flag.name](int count) {
             cli->extra = name;
             cli->extra_count = count;
           },
           flag.description)
        ->expected(0, 1)
        ->type_name("[N]")
        ->check(program::AtLeast(1));
  }
}

}  // namespace xhmap::service
