#include "services/common/service/service_options.h"

#include <stdexcept>

#include "services/common/dds/environment.h"

namespace xhmap::service {

DdsOptions CreateDdsOptions(const config::Dictionary& dds) {
  DdsOptions o;
  o.transport =
      dds.GetChoice("transport", o.transport, {"default", "localhost", "udp", "discovery_client"});
  o.ros_namespace = dds.GetString("namespace", o.ros_namespace);
  o.profiles_file = dds.GetString("profiles_file", o.profiles_file);
  o.domain_id = dds.GetInt("domain_id", o.domain_id, {-1, 232});
  return o;
}

dds::ParticipantOptions ResolveParticipantOptions(const DdsOptions& options,
                                                  const std::string& name) {
  const dds::RosEnvironment env = dds::ReadRosEnvironment();
  dds::ParticipantOptions p;
  p.domain_id = options.domain_id >= 0 ? options.domain_id : env.domain_id;
  p.transport_profile = dds::EffectiveTransportProfile(env, options.transport);
  p.profiles_file = options.profiles_file;
  p.name = name;
  return p;
}

CommandLine ParseCommandLine(int argc, char** argv, const std::string& default_config,
                             const std::vector<std::string>& extra_flags) {
  CommandLine c;
  c.config_path = default_config;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + key + " needs a value");
      return argv[++i];
    };
    if (key == "--help" || key == "-h") {
      c.help = true;
    } else if (key == "--config") {
      c.config_path = value();
    } else if (key == "--profiles") {
      c.profiles_file = value();
    } else if (key == "--domain") {
      const std::string v = value();
      try {
        std::size_t used = 0;
        c.domain_id = std::stoi(v, &used);
        if (used != v.size() || c.domain_id < 0 || c.domain_id > 232) throw std::out_of_range(v);
      } catch (const std::exception&) {
        throw std::invalid_argument("--domain: got '" + v + "', expected an integer in [0, 232]");
      }
    } else {
      bool known = false;
      for (const auto& flag : extra_flags) {
        if (key != flag) continue;
        known = true;
        c.extra = key;
        if (i + 1 < argc && argv[i + 1][0] != '-') {
          const std::string v = argv[++i];
          try {
            c.extra_count = std::stoi(v);
          } catch (const std::exception&) {
            throw std::invalid_argument(key + ": got '" + v + "', expected a count");
          }
        }
      }
      if (!known) throw std::invalid_argument("unknown option '" + key + "'");
    }
  }
  return c;
}

}  // namespace xhmap::service
