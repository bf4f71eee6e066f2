// Joins a running camera and tilt service and prints the frames they state,
// for the service tests' frames scenario:
//
//   xhmap_frames_probe --domain N [--transforms N] [--duration S]
// Lines:
//   READY probe
//   TF parent=P child=C t=X,Y,Z q=QX,QY,QZ,QW   (each transform of rt/tf_static)
//   IMU frame=F                                 (the first rt/tilt/imu sample)
// Exit: 0 once the Imu and N transforms (default 3: the camera's two and the
// IMU's, from two writers) were seen, or after the duration, 2 bad arguments, 4 DDS
// error.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include "ImuPubSubTypes.h"
#include "TFMessagePubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/program/command_line.h"

namespace {

// Larger than any TFMessage of a few transforms and any Imu.
constexpr std::size_t kMaxSampleBytes = 64 * 1024;

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double duration_s = 20.0;
  std::size_t wanted_transforms = 3;
  CLI::App app("Prints the transforms on rt/tf_static and the frame id of rt/tilt/imu.",
               "xhmap_frames_probe");
  xhmap::program::AddDomainOption(app, &domain, "");
  app.add_option("--transforms", wanted_transforms, "transforms to wait for")
      ->capture_default_str();
  app.add_option("--duration", duration_s, "seconds to wait at most")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  xhmap::dds::StopSignal stop;
  try {
    namespace dds = xhmap::dds;
    dds::ParticipantOptions options;
    options.domain_id = domain;
    options.name = "xhmap_frames_probe";
    options.security = dds::ResolveSecurity(dds::ReadSecurityVariables(), {});
    dds::Participant participant(options);
    // The map profile is what ROS 2's static broadcaster uses: reliable,
    // transient local. rt/tf_static has no key and two writers (camera,
    // tilt), so the reader keeps 100 samples, as tf2's static listener does:
    // with keep last 1 the second writer's sample could replace the first
    // before it was taken.
    dds::ReaderLimits tf_limits = dds::SampleLimit(kMaxSampleBytes);
    tf_limits.max_samples = 100;
    dds::Reader<tf2_msgs::msg::dds_::TFMessage_PubSubType> tf_static(participant, "rt/tf_static",
                                                                     "map", tf_limits);
    dds::Reader<sensor_msgs::msg::dds_::Imu_PubSubType> imu(
        participant, "rt/tilt/imu", "sensor_data", dds::SampleLimit(kMaxSampleBytes));
    std::cout << "READY probe" << std::endl;
    tf2_msgs::msg::dds_::TFMessage_ transforms;
    sensor_msgs::msg::dds_::Imu_ sample;
    std::size_t transform_count = 0;
    bool have_imu = false;
    const auto end = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<int>(duration_s * 1000));
    while (!stop.stopped() && std::chrono::steady_clock::now() < end &&
           !(transform_count >= wanted_transforms && have_imu)) {
      tf_static.Wait(std::chrono::milliseconds(50));
      while (tf_static.Take(transforms)) {
        transform_count += transforms.transforms().size();
        for (const auto& t : transforms.transforms()) {
          const auto& v = t.transform().translation();
          const auto& q = t.transform().rotation();
          std::printf("TF parent=%s child=%s t=%.9f,%.9f,%.9f q=%.9f,%.9f,%.9f,%.9f\n",
                      t.header().frame_id().c_str(), t.child_frame_id().c_str(), v.x(), v.y(),
                      v.z(), q.x(), q.y(), q.z(), q.w());
        }
        std::fflush(stdout);
      }
      while (!have_imu && imu.Take(sample)) {
        have_imu = true;
        std::printf("IMU frame=%s\n", sample.header().frame_id().c_str());
        std::fflush(stdout);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "xhmap_frames_probe: " << e.what() << "\n";
    return 4;
  }
}
