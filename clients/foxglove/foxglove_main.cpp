// xhmap-foxglove: the DDS topics of the services, live, to Foxglove (the
// Foxglove WebSocket protocol, foxglove.websocket.v1) and to a browser page,
// on one port.
//
//   xhmap-foxglove [--bind 127.0.0.1] [--port 8765] [--domain N]
//                  [--transport NAME] [--profiles FILE] [TOPIC...]
// Exit: 0 on SIGINT/SIGTERM, 2 bad arguments or an address that cannot be
// listened on, 4 a DDS error.

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "clients/foxglove/bridge_server.h"
#include "clients/foxglove/page.h"
#include "clients/record/message_definition.h"
#include "clients/record/recorded_topics.h"
#include "clients/record/topic_readers.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kExitError = 4;
constexpr char kProgram[] = "xhmap-foxglove";

struct Args {
  std::string bind = "127.0.0.1";
  int port = 8765;
  int domain = -1;  // -1: ROS_DOMAIN_ID
  std::string transport = xhmap::dds::kDefaultTransport;
  std::string profiles;
  std::vector<std::string> topics;
};

std::vector<std::string> DefaultTopics() {
  return {"/obstacles/grid", "/obstacles/tracks", "/obstacles/xhmap", "/diagnostics", "/tilt/imu"};
}

std::string Description() {
  std::string defaults;
  for (const auto& t : DefaultTopics()) defaults += " " + t;
  return "Bridges topics to Foxglove (WebSocket protocol foxglove.websocket.v1: ros2msg schemas,\n"
         "CDR messages as received) and serves a live view of the grid, the tracks and the\n"
         "diagnostics at http://BIND:PORT/, both on one port. A TOPIC is a ROS name\n"
         "(/obstacles/grid, with a namespace /robot1/obstacles/grid) or a DDS name\n"
         "(rt/obstacles/grid) of: " +
         xhmap::record::KnownTopicList() + ".\nDefault:" + defaults +
         ".\nStops on Ctrl-C/SIGTERM. Exit: 0 stopped, 2 bad arguments or the address cannot be\n"
         "listened on, 4 a DDS error.";
}

std::string Url(const std::string& scheme, const std::string& host, unsigned port) {
  const bool v6 = host.find(':') != std::string::npos;
  return scheme + "://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

int Main(int argc, char** argv) {
  namespace record = xhmap::record;
  namespace foxglove = xhmap::foxglove;
  namespace dds = xhmap::dds;
  // First, before any thread starts: the threads inherit its signal mask.
  dds::StopSignal stop;
  Args args;
  CLI::App app(Description(), kProgram);
  app.add_option("--bind", args.bind,
                 "the address to listen on (default 127.0.0.1: this machine only; 0.0.0.0: every "
                 "network)");
  app.add_option("--port", args.port,
                 "the TCP port of HTTP and WebSocket (default 8765; 0: any free)")
      ->check(xhmap::program::IntegerIn(0, 65535));
  xhmap::program::AddDomainOption(app, &args.domain, "ROS_DOMAIN_ID");
  xhmap::program::AddTransportOption(app, &args.transport);
  xhmap::program::AddProfilesOption(app, &args.profiles);
  app.add_option("topics", args.topics, "topics to bridge (default: the five above)");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;

  if (args.topics.empty()) args.topics = DefaultTopics();
  std::string unknown;
  const auto resolved = record::ResolveTopics(args.topics, &unknown);
  if (!resolved) {
    return xhmap::program::RefuseCommandLine(app, "topic '" + unknown +
                                                      "' is not one that can be bridged (" +
                                                      record::KnownTopicList() + ")");
  }
  const std::vector<record::RecordedTopic>& topics = *resolved;
  std::vector<foxglove::Channel> channels;
  for (const record::RecordedTopic& topic : topics) {
    foxglove::Channel c;
    c.id = static_cast<std::uint32_t>(channels.size() + 1);
    c.topic = topic.ros_name;
    c.encoding = "cdr";
    c.schema_name = topic.kind.ros_type;
    c.schema_encoding = "ros2msg";
    c.schema = record::FullMessageDefinition(topic.kind.ros_type);
    channels.push_back(std::move(c));
  }

  foxglove::ServerOptions options;
  options.bind = args.bind;
  options.port = static_cast<std::uint16_t>(args.port);
  std::unique_ptr<foxglove::BridgeServer> server;
  try {
    server = std::make_unique<foxglove::BridgeServer>(options, channels, foxglove::PageHtml());
  } catch (const foxglove::ListenError& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return xhmap::program::kExitUsage;
  }
  dds::Participant participant(dds::RosParticipantOptions(
      dds::ReadRosEnvironment(), args.domain, args.transport, args.profiles, "xhmap_foxglove",
      dds::SecurityConfig{"/xhmap/foxglove", ""}));
  const dds::RosGraph graph(participant, dds::NodeNamespace(""), "foxglove");
  record::TopicReaders readers(participant, topics);
  const auto interrupt = stop.OnStop([&readers] { readers.Interrupt(); });
  server->Start();
  std::string names;
  for (const auto& t : topics) names += " " + t.ros_name;
  std::fprintf(stderr, "%s: serving %s/ (live view) and %s (Foxglove, %s):%s\n", kProgram,
               Url("http", args.bind, server->port()).c_str(),
               Url("ws", args.bind, server->port()).c_str(), foxglove::kSubprotocol, names.c_str());
  const auto sink = [&server](std::size_t topic, const dds::RawSample& sample,
                              std::uint64_t received_ns, std::uint64_t) {
    auto payload = std::make_shared<foxglove::Payload>();
    payload->bytes = sample.bytes;
    payload->received_ns = received_ns;
    server->Publish(topic, std::move(payload));
  };
  const auto report = [&server] {
    const auto now = server->stats();
    std::fprintf(stderr,
                 "%s: %llu clients, %llu messages sent, %llu dropped for slow clients, %llu "
                 "bad requests answered, %llu connections refused\n",
                 kProgram, static_cast<unsigned long long>(now.clients),
                 static_cast<unsigned long long>(now.sent),
                 static_cast<unsigned long long>(now.dropped + now.dropped_posts),
                 static_cast<unsigned long long>(now.statuses),
                 static_cast<unsigned long long>(now.refused));
    return now;
  };
  // Counts every 10 s while they change, and at the end.
  auto next_report = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  foxglove::ServerStats last{};
  while (!stop.stopped()) {
    readers.Poll(std::chrono::milliseconds(100), sink);
    if (std::chrono::steady_clock::now() < next_report) continue;
    next_report += std::chrono::seconds(10);
    const auto now = server->stats();
    if (now.sent != last.sent || now.dropped != last.dropped || now.clients != last.clients) {
      last = report();
    }
  }
  server->Stop();
  report();
  record::ReportOversized(kProgram, readers.oversized());
  std::fprintf(stderr, "%s: stopped\n", kProgram);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain(kProgram, kExitError, [&] { return Main(argc, argv); });
}
