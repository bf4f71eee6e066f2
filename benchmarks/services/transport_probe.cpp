// Where the time of one 640x480 32FC1 DisparityImage (1.2 MB) goes between
// a writer and a reader in another process, stage by stage, against a
// memcpy of the same payload measured in the same process.
//
//   xhmap_transport_probe write --domain N [--frames K] [--rate HZ]
//       writes K frames on rt/stereo/disparity, each stamped with the
//       monotonic clock right before write(); prints serialize and write()
//       (serialize included) per frame
//   xhmap_transport_probe read --domain N [--frames K]
//       takes them with the services' Reader (sensor_data, the obstacle
//       service's limits) and prints, per frame: the reader's thread awake
//       after write() began, take() (deserialize included), deserialize, and
//       write() began -> sample taken
// Both print median and p99 [ms] and each median / memcpy median. The two
// processes share CLOCK_MONOTONIC (one host). With --shared on both, the
// writer and reader share memory (data sharing) as the camera and obstacle
// services do; without it samples go through the transport.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "DisparityImagePubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"

namespace {

namespace edds = eprosima::fastdds::dds;
using DisparityType = stereo_msgs::msg::dds_::DisparityImage_PubSubType;
using Disparity = stereo_msgs::msg::dds_::DisparityImage_;

constexpr char kTopic[] = "rt/stereo/disparity";
constexpr char kProfile[] = "sensor_data";
constexpr int kWidth = 640, kHeight = 480;
constexpr std::size_t kPayloadBytes = std::size_t{4} * kWidth * kHeight;

std::int64_t NowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// The services' type support of DisparityImage with its serialize and
// deserialize timed (the last call of each) [ns]; a 'shared_bound' as
// CheckedType's.
class TimedType : public xhmap::dds::CheckedType<DisparityType> {
 public:
  explicit TimedType(std::uint32_t shared_bound) : CheckedType(shared_bound) {}
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const std::int64_t start = NowNs();
    const bool ok = DisparityType::serialize(data, payload);
    serialize_ns.store(NowNs() - start);
    return ok;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    const std::int64_t start = NowNs();
    const bool ok = CheckedType<DisparityType>::deserialize(payload, data);
    deserialize_ns.store(NowNs() - start);
    return ok;
  }
  std::atomic<std::int64_t> serialize_ns{0};
  std::atomic<std::int64_t> deserialize_ns{0};
};

// Registers a TimedType on 'participant' before its topic takes the plain one.
TimedType& RegisterTimedType(xhmap::dds::Participant& participant, std::uint32_t bound) {
  auto* timed = new TimedType(participant.shares_memory() ? bound : 0);
  const edds::TypeSupport type(timed);  // the participant keeps it
  if (type.register_type(participant.get()) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw xhmap::dds::DdsError("cannot register the timed DisparityImage type");
  }
  return *timed;
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// memcpy of the payload between two buffers touched before [ms], per copy.
std::vector<double> MemcpyMs(int repeats) {
  std::vector<std::uint8_t> from(kPayloadBytes, 1), to(kPayloadBytes, 2);
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    from[static_cast<std::size_t>(i) % kPayloadBytes] = static_cast<std::uint8_t>(i);
    const std::int64_t start = NowNs();
    std::memcpy(to.data(), from.data(), kPayloadBytes);
    ms.push_back((NowNs() - start) * 1e-6);
  }
  if (to[0] == 0xff) std::printf(" ");  // keeps the copies
  return ms;
}

struct Stage {
  const char* name;
  std::vector<double> ms;
};

void PrintStages(const std::vector<Stage>& stages) {
  const double copy = Percentile(MemcpyMs(200), 0.5);
  std::printf("memcpy of %zu bytes: median %.3f ms\n", kPayloadBytes, copy);
  for (const Stage& s : stages) {
    const double median = Percentile(s.ms, 0.5);
    std::printf("%-34s median %7.3f ms  p99 %7.3f ms  = %6.1f memcpy  (%zu)\n", s.name, median,
                Percentile(s.ms, 0.99), copy > 0 ? median / copy : 0.0, s.ms.size());
  }
}

xhmap::dds::ParticipantOptions ProbeParticipant(int domain, const std::string& transport,
                                                const char* name) {
  xhmap::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.transport_profile = transport;
  po.name = name;
  return po;
}

int Write(const xhmap::dds::StopSignal& stop, int domain, const std::string& transport,
          std::uint32_t bound, int frames, double rate_hz) {
  xhmap::dds::Participant participant(ProbeParticipant(domain, transport, "xhmap_transport_write"));
  TimedType& timed = RegisterTimedType(participant, bound);
  xhmap::dds::Writer<DisparityType> writer(participant, kTopic, kProfile, bound);
  if (!writer.WaitForReaders(1, std::chrono::seconds(20))) {
    std::fprintf(stderr, "transport probe: no reader matched\n");
    return 3;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  Disparity m;
  m.header().frame_id("stereo_left");
  m.image().width(kWidth);
  m.image().height(kHeight);
  m.image().encoding("32FC1");
  m.image().step(4 * kWidth);
  m.image().data().resize(kPayloadBytes);
  for (std::size_t i = 0; i < kPayloadBytes; ++i)
    m.image().data()[i] = static_cast<std::uint8_t>(i);
  m.f(500.0f);
  m.t(0.12f);
  Stage serialize{"serialize", {}}, write{"write() (serialize included)", {}};
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < frames && !stop.stopped(); ++k) {
    const std::int64_t start = NowNs();
    m.header().stamp().sec(static_cast<std::int32_t>(start / 1000000000));
    m.header().stamp().nanosec(static_cast<std::uint32_t>(start % 1000000000));
    m.image().header(m.header());
    writer.Write(m);
    write.ms.push_back((NowNs() - start) * 1e-6);
    serialize.ms.push_back(timed.serialize_ns.load() * 1e-6);
    next += period;
    std::this_thread::sleep_until(next);
  }
  std::printf("writer: %d frames at %.0f Hz\n", frames, rate_hz);
  PrintStages({serialize, write});
  return 0;
}

int Read(const xhmap::dds::StopSignal& stop, int domain, const std::string& transport,
         std::uint32_t bound, int frames, double seconds) {
  xhmap::dds::Participant participant(ProbeParticipant(domain, transport, "xhmap_transport_read"));
  TimedType& timed = RegisterTimedType(participant, bound);
  xhmap::dds::ReaderLimits limits = xhmap::dds::SampleLimit(xhmap::dds::SampleBytes(kPayloadBytes));
  limits.share_memory = bound > 0;
  xhmap::dds::Reader<DisparityType> reader(participant, kTopic, kProfile, limits);
  Disparity d;
  Stage awake{"write() began -> reader awake", {}}, take{"take() (deserialize included)", {}},
      deserialize{"deserialize", {}}, total{"write() began -> taken", {}};
  const std::int64_t end = NowNs() + static_cast<std::int64_t>(seconds * 1e9);
  while (static_cast<int>(total.ms.size()) < frames && NowNs() < end && !stop.stopped()) {
    if (!reader.Wait(std::chrono::milliseconds(100))) continue;
    std::int64_t woke = NowNs(), take_start = woke;
    while (reader.Take(d)) {
      const std::int64_t taken = NowNs();
      const std::int64_t sent =
          std::int64_t{d.header().stamp().sec()} * 1000000000 + d.header().stamp().nanosec();
      awake.ms.push_back((woke - sent) * 1e-6);
      take.ms.push_back((taken - take_start) * 1e-6);
      deserialize.ms.push_back(timed.deserialize_ns.load() * 1e-6);
      total.ms.push_back((taken - sent) * 1e-6);
      woke = take_start = NowNs();  // a second sample in one wake-up was waiting already
    }
  }
  std::printf("reader: %zu of %d frames\n", total.ms.size(), frames);
  if (total.ms.empty()) return 1;
  PrintStages({awake, take, deserialize, total});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const xhmap::dds::StopSignal stop;  // SIGTERM ends a run with DDS shut down
  std::string role, transport = "localhost";
  int domain = -1, frames = 300;
  double rate = 30.0;
  bool shared = false;
  CLI::App app(
      "write: writes 640x480 32FC1 disparity images; read: takes them and prints where the\n"
      "time went, stage by stage, against a memcpy of the payload.",
      "xhmap_transport_probe");
  app.add_option("ROLE", role, "write or read")
      ->required()
      ->check(CLI::IsMember({"write", "read"}));
  xhmap::program::AddDomainOption(app, &domain, "");
  xhmap::program::AddTransportOption(app, &transport);
  app.add_option("--frames", frames, "frames to write or take")
      ->check(xhmap::program::AtLeast(1))
      ->capture_default_str();
  app.add_option("--rate", rate, "frames per second")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_flag("--shared", shared,
               "the writer and reader share memory (data sharing) as the camera and obstacle "
               "services do");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  try {
    const std::uint32_t bound = shared ? xhmap::dds::SampleBytes(kPayloadBytes) : 0;
    return role == "write" ? Write(stop, domain, transport, bound, frames, rate)
                           : Read(stop, domain, transport, bound, frames, 30.0 + frames / rate);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "transport probe: %s\n", e.what());
    return 4;
  }
}
