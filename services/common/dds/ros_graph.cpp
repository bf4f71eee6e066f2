#include "services/common/dds/ros_graph.h"

#include <algorithm>
#include <cctype>

namespace xhmap::dds {

namespace rdc = rmw_dds_common::msg::dds_;

Gid GidOf(const eprosima::fastrtps::rtps::GUID_t& guid) {
  static_assert(sizeof(guid.guidPrefix.value) + sizeof(guid.entityId.value) == Gid().size(),
                "a GUID fills a Jazzy gid exactly");
  Gid gid{};
  auto end =
      std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), gid.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), end);
  return gid;
}

rdc::Gid_ ToMessage(const Gid& gid) {
  rdc::Gid_ message;
  message.data(gid);
  return message;
}

std::string NodeNamespace(const std::string& ros_namespace) {
  // Slashes around it are dropped, as TopicName drops them.
  const std::size_t begin = ros_namespace.find_first_not_of('/');
  if (begin == std::string::npos) return "/xhmap";
  const std::size_t end = ros_namespace.find_last_not_of('/') + 1;
  return "/" + ros_namespace.substr(begin, end - begin) + "/xhmap";
}

namespace {

bool IsToken(const std::string& text, std::size_t begin, std::size_t end) {
  if (begin == end || std::isdigit(static_cast<unsigned char>(text[begin]))) return false;
  return std::all_of(text.begin() + begin, text.begin() + end, [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool IsAbsoluteNamespace(const std::string& ns) {
  if (ns == "/") return true;
  if (ns.empty() || ns[0] != '/') return false;
  for (std::size_t begin = 1; begin <= ns.size();) {
    const std::size_t end = std::min(ns.find('/', begin), ns.size());
    if (!IsToken(ns, begin, end)) return false;
    begin = end + 1;
  }
  return true;
}

}  // namespace

void CheckNodeName(const std::string& node_namespace, const std::string& node_name) {
  const auto quoted = [](const std::string& s) { return "'" + s + "'"; };
  if (node_namespace.size() > kMaxNodeNameChars || !IsAbsoluteNamespace(node_namespace)) {
    throw DdsError("node namespace " + quoted(node_namespace) +
                   " is not an absolute ROS 2 namespace of at most " +
                   std::to_string(kMaxNodeNameChars) +
                   " characters (\"/\" or \"/a/b\": letters, digits, '_', no token "
                   "starting with a digit)");
  }
  if (node_name.size() > kMaxNodeNameChars || !IsToken(node_name, 0, node_name.size())) {
    throw DdsError("node name " + quoted(node_name) + " is not a ROS 2 node name of at most " +
                   std::to_string(kMaxNodeNameChars) +
                   " characters (letters, digits, '_', not starting with a digit)");
  }
}

RosGraph::RosGraph(Participant& participant, const std::string& node_namespace,
                   const std::string& node_name)
    : participant_(participant), writer_(participant, kRosDiscoveryTopic, kRosDiscoveryProfile) {
  CheckNodeName(node_namespace, node_name);
  info_.gid(ToMessage(GidOf(participant.get()->guid())));
  rdc::NodeEntitiesInfo_ node;
  node.node_namespace(node_namespace);
  node.node_name(node_name);
  info_.node_entities_info_seq().push_back(node);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Publish();
  }
  participant.set_endpoint_observer(this);
}

RosGraph::~RosGraph() { participant_.set_endpoint_observer(nullptr); }

void RosGraph::EndpointAdded(const eprosima::fastrtps::rtps::GUID_t& guid, EndpointKind kind) {
  std::lock_guard<std::mutex> lock(mutex_);
  (kind == EndpointKind::kWriter ? writers_ : readers_).push_back(GidOf(guid));
  Publish();
}

void RosGraph::EndpointRemoved(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::lock_guard<std::mutex> lock(mutex_);
  const Gid gid = GidOf(guid);
  for (auto* list : {&writers_, &readers_}) {
    list->erase(std::remove(list->begin(), list->end(), gid), list->end());
  }
  Publish();
}

rdc::ParticipantEntitiesInfo_ RosGraph::Info() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return info_;
}

void RosGraph::Publish() {
  const auto to_messages = [](const std::vector<Gid>& gids) {
    std::vector<rdc::Gid_> messages;
    messages.reserve(gids.size());
    for (const Gid& gid : gids) messages.push_back(ToMessage(gid));
    return messages;
  };
  rdc::NodeEntitiesInfo_& node = info_.node_entities_info_seq().front();
  node.reader_gid_seq(to_messages(readers_));
  node.writer_gid_seq(to_messages(writers_));
  // A refused write is logged by the writer; the next change publishes again.
  writer_.Write(info_);
}

}  // namespace xhmap::dds
