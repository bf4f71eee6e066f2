#include "services/common/dds/environment.h"

#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "services/common/text/fields.h"

namespace xhmap::dds {

namespace {

constexpr unsigned long kMaxDomainId = 232;
// rmw's limit for one static peer, terminating zero included.
constexpr std::size_t kMaxPeerLength = 256;

// The variable's value; "" when unset.
std::string Get(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

int ReadDomainId(const std::string& text, std::vector<std::string>& warnings) {
  if (text.empty()) return 0;
  const std::string expected =
      "', expected an integer in [0, " + std::to_string(kMaxDomainId) + "]";
  char* end = nullptr;
  const unsigned long id = std::strtoul(text.c_str(), &end, 0);
  if (end == text.c_str()) throw std::invalid_argument("ROS_DOMAIN_ID: got '" + text + expected);
  // A minus sign makes strtoul wrap around, so "-1" lands here too.
  if (id > kMaxDomainId) throw std::invalid_argument("ROS_DOMAIN_ID: got '" + text + expected);
  if (*end != '\0') {
    warnings.push_back("ROS_DOMAIN_ID: got '" + text + "', reading " + std::to_string(id) +
                       " and ignoring '" + end + "' as rcl does");
  }
  return static_cast<int>(id);
}

DiscoveryRange ReadRange(const std::string& text, std::vector<std::string>& warnings) {
  if (text.empty() || text == "SUBNET") return DiscoveryRange::kSubnet;
  if (text == "OFF") return DiscoveryRange::kOff;
  if (text == "LOCALHOST") return DiscoveryRange::kLocalhost;
  if (text == "SYSTEM_DEFAULT") return DiscoveryRange::kSystemDefault;
  warnings.push_back("ROS_AUTOMATIC_DISCOVERY_RANGE: got '" + text +
                     "', expected OFF, LOCALHOST, SUBNET or SYSTEM_DEFAULT; using LOCALHOST "
                     "as rcl does");
  return DiscoveryRange::kLocalhost;
}

std::vector<std::string> ReadPeers(const std::string& text, std::vector<std::string>& warnings) {
  std::vector<std::string> peers;
  for (std::string& peer : text::Split(text, ';')) {
    if (peer.size() >= kMaxPeerLength) {
      warnings.push_back("ROS_STATIC_PEERS: skipping a peer of " + std::to_string(peer.size()) +
                         " characters (at most " + std::to_string(kMaxPeerLength - 1) + ")");
    } else if (!peer.empty()) {
      peers.push_back(std::move(peer));
    }
  }
  return peers;
}

}  // namespace

const char* DiscoveryRangeName(DiscoveryRange range) {
  switch (range) {
    case DiscoveryRange::kOff:
      return "OFF";
    case DiscoveryRange::kLocalhost:
      return "LOCALHOST";
    case DiscoveryRange::kSubnet:
      return "SUBNET";
    case DiscoveryRange::kSystemDefault:
      return "SYSTEM_DEFAULT";
  }
  return "?";
}

SecurityVariables ReadSecurityVariables() {
  SecurityVariables v;
  v.enable = Get("ROS_SECURITY_ENABLE");
  v.strategy = Get("ROS_SECURITY_STRATEGY");
  v.keystore = Get("ROS_SECURITY_KEYSTORE");
  v.enclave_override = Get("ROS_SECURITY_ENCLAVE_OVERRIDE");
  return v;
}

RosEnvironment ReadRosEnvironment() {
  RosEnvironment env;
  env.security = ReadSecurityVariables();
  env.domain_id = ReadDomainId(Get("ROS_DOMAIN_ID"), env.warnings);
  const std::string range = Get("ROS_AUTOMATIC_DISCOVERY_RANGE");
  const std::string peers = Get("ROS_STATIC_PEERS");
  if (Get("ROS_LOCALHOST_ONLY").rfind('1', 0) == 0) {
    env.range = DiscoveryRange::kLocalhost;
    if (!range.empty() || !peers.empty()) {
      env.warnings.push_back(
          "ROS_LOCALHOST_ONLY=1 (deprecated) wins: ROS_AUTOMATIC_DISCOVERY_RANGE and "
          "ROS_STATIC_PEERS are ignored, as rcl does");
    }
    return env;
  }
  env.range = ReadRange(range, env.warnings);
  if (env.range == DiscoveryRange::kOff) {
    if (!peers.empty()) {
      env.warnings.push_back(
          "ROS_STATIC_PEERS ignored: ROS_AUTOMATIC_DISCOVERY_RANGE is OFF, as rcl does");
    }
    return env;
  }
  env.static_peers = ReadPeers(peers, env.warnings);
  if (!env.static_peers.empty() && env.range == DiscoveryRange::kSystemDefault) {
    env.warnings.push_back(
        "ROS_STATIC_PEERS ignored: ROS_AUTOMATIC_DISCOVERY_RANGE is SYSTEM_DEFAULT, as "
        "rmw_fastrtps does");
  }
  return env;
}

Discovery ResolveDiscovery(const RosEnvironment& env, const std::string& configured) {
  Discovery d;
  switch (env.range) {
    case DiscoveryRange::kOff:
      d.transport_profile = "localhost";
      d.off = true;
      break;
    case DiscoveryRange::kLocalhost:
      d.transport_profile = "localhost";
      d.initial_peers = env.static_peers;
      d.initial_peers.push_back(kLoopbackPeer);
      break;
    case DiscoveryRange::kSubnet:
      d.transport_profile = configured;
      d.initial_peers = env.static_peers;
      if (!d.initial_peers.empty()) d.initial_peers.push_back(kDefaultMulticastGroup);
      break;
    case DiscoveryRange::kSystemDefault:
      break;
  }
  return d;
}

std::string TopicName(const std::string& ros_namespace, const std::string& name) {
  std::string ns = ros_namespace;
  while (!ns.empty() && ns.front() == '/') ns.erase(ns.begin());
  while (!ns.empty() && ns.back() == '/') ns.pop_back();
  std::string n = name;
  while (!n.empty() && n.front() == '/') n.erase(n.begin());
  return ns.empty() ? "rt/" + n : "rt/" + ns + "/" + n;
}

}  // namespace xhmap::dds
