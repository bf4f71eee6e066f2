// xhmap_raw_publisher: sends hostile samples, as bytes, to a topic.
//
//   xhmap_raw_publisher --domain N --case NAME [--topic T] [--type disparity|imu]
//                       [--count K] [--rate HZ] [--width W] [--height H]
//                       [--profile P] [--wait S] [--settle S] [--linger S]
//                       [--unmatched]
//
// Disparity cases: see ParseHostileCase (tests/dds/hostile_samples.h).
// IMU cases: good, future, truncated, nan. Waits up to --wait seconds for a
// reader (with --unmatched it prints "NO READER" and sends all the same, as
// an intruder would), waits --settle seconds more, sends --count samples at
// --rate, prints "SENT <n>", lingers so the last ones are delivered. Exit 0
// sent, 1 no reader, 2 bad arguments.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>

#include "services/common/dds/environment.h"
#include "services/common/dds/raw_bytes_type.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"
#include "tests/dds/hostile_samples.h"

namespace {

struct Args {
  int domain = -1;
  std::string topic;
  std::string type = "disparity";
  std::string name = "bad_bool";
  int count = 1;
  double rate_hz = 10.0;
  unsigned width = 64;
  unsigned height = 48;
  std::string profile = "sensor_data";
  double wait_s = 20.0;
  // Our writer matching the reader says nothing of the reader matching our
  // writer, and a best-effort reader drops samples of writers it has not
  // matched yet. 0.3 s was once too short on a loaded machine: all three
  // future-stamped IMU samples of a hostile-bytes case were lost.
  double settle_s = 1.0;
  double linger_s = 1.0;
};

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The bytes of sample 'i' of the run.
std::vector<std::uint8_t> Sample(const Args& a, xhmap::testing::HostileCase c) {
  const double now = Now();
  if (a.type == "disparity")
    return xhmap::testing::HostileDisparityBytes(c, a.width, a.height, now);
  if (a.name == "future") return xhmap::testing::ImuBytes(std::numeric_limits<std::int32_t>::max());
  if (a.name == "nan") return xhmap::testing::ImuBytes(now, std::nan(""));
  auto bytes = xhmap::testing::ImuBytes(now);
  if (a.name == "truncated") bytes.resize(bytes.size() / 2);
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  xhmap::dds::StopSignal stop;
  Args a;
  CLI::App app(
      "Publishes hostile samples (bytes as they are) on a topic over the localhost profile.\n"
      "Exit: 0 sent, 1 no reader or a DDS error, 2 bad arguments.",
      "xhmap_raw_publisher");
  xhmap::program::AddDomainOption(app, &a.domain, "");
  app.add_option("--topic", a.topic, "DDS topic (default rt/stereo/disparity or rt/tilt/imu)");
  app.add_option("--type", a.type, "sample type")
      ->check(CLI::IsMember({"disparity", "imu"}))
      ->capture_default_str();
  app.add_option("--case", a.name,
                 "what is wrong with the samples (disparity: see tests/dds/hostile_samples.h; "
                 "imu: good, future, truncated or nan)")
      ->capture_default_str();
  app.add_option("--count", a.count, "samples to send")
      ->check(xhmap::program::AtLeast(0))
      ->capture_default_str();
  app.add_option("--rate", a.rate_hz, "samples per second")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--width", a.width, "disparity image width [px]")->capture_default_str();
  app.add_option("--height", a.height, "disparity image height [px]")->capture_default_str();
  app.add_option("--profile", a.profile, "QoS profile of the writer")->capture_default_str();
  app.add_option("--wait", a.wait_s, "seconds to wait for a reader")
      ->check(xhmap::program::NonNegative())
      ->capture_default_str();
  app.add_option("--settle", a.settle_s,
                 "seconds between the reader's match and the first sample, for the reader's "
                 "side of discovery")
      ->check(xhmap::program::NonNegative())
      ->capture_default_str();
  app.add_option("--linger", a.linger_s, "seconds to stay after the last sample")
      ->check(xhmap::program::NonNegative())
      ->capture_default_str();
  bool unmatched = false;
  app.add_flag("--unmatched", unmatched, "send even when no reader matched within --wait");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  xhmap::testing::HostileCase c = xhmap::testing::HostileCase::kGood;
  const bool imu = a.type == "imu";
  if (imu ? !(a.name == "good" || a.name == "future" || a.name == "truncated" || a.name == "nan")
          : !xhmap::testing::ParseHostileCase(a.name, c)) {
    return xhmap::program::RefuseCommandLine(
        app, "--case: unknown " + a.type + " case '" + a.name + "'");
  }
  if (a.topic.empty()) a.topic = imu ? "rt/tilt/imu" : "rt/stereo/disparity";
  try {
    xhmap::dds::ParticipantOptions options;
    options.domain_id = a.domain;
    options.transport_profile = "localhost";  // never off this machine
    options.name = "xhmap_raw_publisher";
    options.security = xhmap::dds::ResolveSecurity(xhmap::dds::ReadSecurityVariables(), {});
    xhmap::dds::Participant participant(options);
    xhmap::dds::RawWriter writer(
        participant, a.topic,
        imu ? "sensor_msgs::msg::dds_::Imu_" : "stereo_msgs::msg::dds_::DisparityImage_",
        a.profile);
    if (!writer.WaitForReaders(1, std::chrono::milliseconds(static_cast<int>(a.wait_s * 1e3)))) {
      std::cerr << "xhmap_raw_publisher: no reader on " << a.topic << "\n";
      if (!unmatched) return 1;
      std::printf("NO READER\n");
    }
    stop.WaitFor(std::chrono::milliseconds(static_cast<int>(a.settle_s * 1e3)));
    int sent = 0;
    const auto period = std::chrono::duration<double>(1.0 / a.rate_hz);
    for (; sent < a.count && !stop.stopped(); ++sent) {
      if (!writer.Write(Sample(a, c))) std::cerr << "xhmap_raw_publisher: write failed\n";
      if (sent + 1 < a.count)
        stop.WaitFor(std::chrono::duration_cast<std::chrono::nanoseconds>(period));
    }
    std::printf("SENT %d\n", sent);
    std::fflush(stdout);
    stop.WaitFor(std::chrono::milliseconds(static_cast<int>(a.linger_s * 1e3)));
  } catch (const std::exception& e) {
    std::cerr << "xhmap_raw_publisher: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
