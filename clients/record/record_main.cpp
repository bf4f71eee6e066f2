// xhmap-record: records DDS topics into an MCAP file that rosbag2's MCAP
// storage, Foxglove and the MCAP libraries read.
//
//   xhmap-record --output FILE.mcap [--duration S] [--compression zstd|lz4|none]
//                [--chunk-size BYTES] [--domain N] [--transport NAME]
//                [--profiles FILE] [TOPIC...]
// Exit: 0 after the duration or on SIGINT/SIGTERM (the file is complete),
// 2 bad arguments or an output file that cannot be created, 4 a DDS or
// write error (the file is still closed with its summary when it can be).

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "clients/record/recorded_topics.h"
#include "clients/record/recorder.h"
#include "services/common/dds/environment.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/ros_graph.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/mcap/chunk_compression.h"
#include "services/common/mcap/mcap_writer.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr int kExitError = 4;
constexpr char kProgram[] = "xhmap-record";

struct Args {
  std::string output;
  double duration_s = 0.0;  // 0: until stopped
  xhmap::mcap::Compression compression = xhmap::mcap::Compression::kZstd;
  std::size_t chunk_size = 4u << 20;
  int domain = -1;  // -1: ROS_DOMAIN_ID
  std::string transport = xhmap::dds::kDefaultTransport;
  std::string profiles;
  std::vector<std::string> topics;
};

std::string Description() {
  std::string defaults;
  for (const auto& t : xhmap::record::DefaultTopics()) defaults += " " + t;
  return "Records topics into an MCAP file as rosbag2 does (profile ros2, ros2msg schemas, CDR\n"
         "messages as received, ROS topic names, chunked and indexed). A TOPIC is a ROS name\n"
         "(/obstacles/grid, with a namespace /robot1/obstacles/grid) or a DDS name\n"
         "(rt/obstacles/grid) of: " +
         xhmap::record::KnownTopicList() + ".\nDefault:" + defaults +
         ".\nStops after --duration or on Ctrl-C/SIGTERM; progress on stderr once a second.\n"
         "Exit: 0 done, 2 bad arguments or output not writable, 4 a DDS or write error.";
}

void Progress(const xhmap::mcap::McapWriter& writer, double elapsed_s) {
  std::fprintf(stderr, "%s: %.0f s, %llu messages, %.1f MB written\n", kProgram, elapsed_s,
               static_cast<unsigned long long>(writer.message_count()),
               writer.bytes_written() / 1e6);
}

int Main(int argc, char** argv) {
  namespace record = xhmap::record;
  namespace mcap = xhmap::mcap;
  Args args;
  CLI::App app(Description(), kProgram);
  app.add_option("--output", args.output, "the MCAP file to write (replaced if it exists)")
      ->required();
  app.add_option("--duration", args.duration_s, "stop after S seconds (default 0: until stopped)")
      ->check(xhmap::program::NonNegative());
  const std::map<std::string, mcap::Compression> compressions = {
      {"zstd", mcap::Compression::kZstd},
      {"lz4", mcap::Compression::kLz4},
      {"none", mcap::Compression::kNone}};
  xhmap::program::AddChoiceOption(app, "--compression", compressions, &args.compression,
                                  "chunk compression: zstd (default), lz4 or none");
  app.add_option("--chunk-size", args.chunk_size,
                 "uncompressed bytes after which a chunk is written (default 4194304)")
      ->check(xhmap::program::IntegerIn(1024, 1ll << 30));
  xhmap::program::AddDomainOption(app, &args.domain, "ROS_DOMAIN_ID");
  xhmap::program::AddTransportOption(app, &args.transport);
  xhmap::program::AddProfilesOption(app, &args.profiles);
  app.add_option("topics", args.topics, "topics to record (default: the five above)");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;

  if (args.topics.empty()) args.topics = record::DefaultTopics();
  std::string unknown;
  const auto resolved = record::ResolveTopics(args.topics, &unknown);
  if (!resolved) {
    return xhmap::program::RefuseCommandLine(app, "topic '" + unknown +
                                                      "' is not one that can be recorded (" +
                                                      record::KnownTopicList() + ")");
  }
  const std::vector<record::RecordedTopic>& topics = *resolved;

  xhmap::dds::StopSignal stop;
  mcap::McapWriterOptions options;
  options.compression = args.compression;
  options.chunk_size = args.chunk_size;
  std::unique_ptr<mcap::McapWriter> writer;
  try {
    writer = std::make_unique<mcap::McapWriter>(args.output, options);
  } catch (const mcap::OutputError& e) {
    std::fprintf(stderr, "%s: --output: %s\n", kProgram, e.what());
    return xhmap::program::kExitUsage;
  }
  namespace dds = xhmap::dds;
  dds::Participant participant(dds::RosParticipantOptions(
      dds::ReadRosEnvironment(), args.domain, args.transport, args.profiles, "xhmap_record",
      dds::SecurityConfig{"/xhmap/recorder", ""}));
  const dds::RosGraph graph(participant, dds::NodeNamespace(""), "recorder");
  record::Recorder recorder(participant, *writer, topics);
  const auto interrupt = stop.OnStop([&recorder] { recorder.Interrupt(); });
  std::string names;
  for (const auto& t : topics) names += " " + t.ros_name;
  std::fprintf(stderr, "%s: recording%s into %s (%s)\n", kProgram, names.c_str(),
               args.output.c_str(), mcap::CompressionName(args.compression).c_str());
  const auto start = std::chrono::steady_clock::now();
  auto next_progress = start + std::chrono::seconds(1);
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  while (!stop.stopped() && (args.duration_s <= 0 || elapsed() < args.duration_s)) {
    recorder.Poll(std::chrono::milliseconds(100));
    if (std::chrono::steady_clock::now() >= next_progress) {
      Progress(*writer, elapsed());
      next_progress += std::chrono::seconds(1);
    }
  }
  recorder.Poll(std::chrono::milliseconds(0));
  writer->Close();
  Progress(*writer, elapsed());
  record::ReportOversized(kProgram, recorder.oversized());
  std::fprintf(stderr, "%s: wrote %s: %llu messages in %u chunks\n", kProgram, args.output.c_str(),
               static_cast<unsigned long long>(writer->message_count()), writer->chunk_count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain(kProgram, kExitError, [&] { return Main(argc, argv); });
}
