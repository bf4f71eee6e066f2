// One participant of the discovery tests (tests/dds/discovery_test.py):
// writes its own topic and reads the topics of the named peers, with the
// participant the services make (the configured transport after the ROS 2
// environment variables).
//
//   xhmap_discovery_peer --name NAME [--peers A,B,...] [--domain N]
//                        [--transport T] [--profiles FILE] [--timeout S]
//
// Prints "READY" once its entities exist, "SAW P" on the first sample from
// peer P and "ALL" once every peer was seen; runs until SIGINT/SIGTERM or
// --timeout. Exit: 0 every peer seen, 2 bad arguments or environment, 3 some
// peer unseen, 4 DDS error.

#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ImuPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"
#include "services/common/service/service_options.h"
#include "services/common/text/fields.h"

namespace {

using sensor_msgs::msg::dds_::Imu_;
using sensor_msgs::msg::dds_::Imu_PubSubType;
using Reader = xhmap::dds::Reader<Imu_PubSubType>;

constexpr int kExitUsage = 2;
constexpr int kExitUnseen = 3;
constexpr int kExitDds = 4;
constexpr auto kPeriod = std::chrono::milliseconds(100);

std::string PeerTopic(const std::string& name) { return "rt/xhmap_test/discovery/" + name; }

struct Peer {
  std::string name;
  std::unique_ptr<Reader> reader;
  bool seen = false;
};

// Publishes and reads until stopped or 'timeout_s'; the exit status.
int Run(xhmap::dds::Participant& participant, const std::string& name,
        const std::vector<std::string>& peer_names, double timeout_s,
        xhmap::dds::StopSignal& stop) {
  xhmap::dds::Writer<Imu_PubSubType> writer(participant, PeerTopic(name), "default");
  std::vector<Peer> peers;
  for (const std::string& p : peer_names) {
    peers.push_back({p, std::make_unique<Reader>(participant, PeerTopic(p), "default"), false});
  }
  std::cout << "READY" << std::endl;
  Imu_ out;
  out.header().frame_id(name);
  Imu_ in;
  std::size_t seen = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(timeout_s));
  while (!stop.stopped() && std::chrono::steady_clock::now() < deadline) {
    writer.Write(out);
    for (Peer& peer : peers) {
      while (peer.reader->Take(in)) {
        if (peer.seen || in.header().frame_id() != peer.name) continue;
        peer.seen = true;
        std::cout << "SAW " << peer.name << std::endl;
        if (++seen == peers.size()) std::cout << "ALL" << std::endl;
      }
    }
    stop.WaitFor(kPeriod);
  }
  return seen == peers.size() ? 0 : kExitUnseen;
}

}  // namespace

int main(int argc, char** argv) {
  xhmap::dds::StopSignal stop;
  std::string name;
  std::string peer_list;
  double timeout_s = 60.0;
  xhmap::service::DdsOptions dds;
  CLI::App app("A participant that writes its own topic and reads its peers' topics.",
               "xhmap_discovery_peer");
  app.add_option("--name", name, "this participant's name (its topic)")->required();
  app.add_option("--peers", peer_list, "comma-separated names of the peers to see");
  xhmap::program::AddDomainOption(app, &dds.domain_id, "ROS_DOMAIN_ID");
  xhmap::program::AddTransportOption(app, &dds.transport);
  xhmap::program::AddProfilesOption(app, &dds.profiles_file);
  app.add_option("--timeout", timeout_s, "seconds to run at most")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  std::vector<std::string> peers;
  for (const std::string& p : xhmap::text::Split(peer_list, ',')) {
    if (!p.empty()) peers.push_back(p);
  }
  xhmap::dds::ParticipantOptions options;
  try {
    options = xhmap::service::ResolveParticipantOptions(dds, "xhmap_discovery_peer_" + name);
  } catch (const std::exception& e) {
    std::cerr << "xhmap_discovery_peer: " << e.what() << "\n";
    return kExitUsage;
  }
  try {
    xhmap::dds::Participant participant(options);
    return Run(participant, name, peers, timeout_s, stop);
  } catch (const std::exception& e) {
    std::cerr << "xhmap_discovery_peer: " << e.what() << "\n";
    return kExitDds;
  }
}
