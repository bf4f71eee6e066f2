#include "services/common/dds/environment.h"

#include <cstdlib>
#include <stdexcept>

namespace xhmap::dds {

RosEnvironment ReadRosEnvironment() {
  RosEnvironment env;
  if (const char* id = std::getenv("ROS_DOMAIN_ID"); id != nullptr && *id != '\0') {
    char* end = nullptr;
    const long v = std::strtol(id, &end, 10);
    if (*end != '\0' || v < 0 || v > 232) {
      throw std::invalid_argument(std::string("ROS_DOMAIN_ID: got '") + id +
                                  "', expected an integer in [0, 232]");
    }
    env.domain_id = static_cast<int>(v);
  }
  if (const char* lo = std::getenv("ROS_LOCALHOST_ONLY"); lo != nullptr) {
    env.localhost_only = std::string(lo) == "1";
  }
  return env;
}

std::string EffectiveTransportProfile(const RosEnvironment& env, const std::string& configured) {
  return env.localhost_only ? "localhost" : configured;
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
