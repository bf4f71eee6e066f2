// End-to-end latency of the obstacle service against the raw DDS latency of
// the same disparity payload, measured in the same run.
//
//   xhmap_latency_probe publish --domain N --rate HZ --seconds S
//       publishes a rendered 640x480 32FC1 disparity of the demo scene on
//       rt/stereo/disparity, stamped with the wall clock at write time
//       (--rate 0: as fast as the writer goes); --no-data-sharing: through
//       the transports, not the shared pool the camera service offers
//   xhmap_latency_probe measure --domain N --seconds S
//       receives rt/stereo/disparity (raw) and rt/obstacles/grid (the
//       service's answer, stamped like the frame it came from) and prints
//       median and p99 of now - stamp for both, the ratio, and the rate of
//       grids received.
// Processes run on one machine, so they share the wall clock.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "DisparityImagePubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/camera/scene/scene_options.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topic_limits.h"
#include "services/common/program/command_line.h"
#include "services/common/service/diagnostics.h"

namespace {

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

// The disparity stream, raw: the topic and the profile the camera service
// publishes it with.
constexpr char kDisparityTopic[] = "rt/stereo/disparity";
constexpr char kDisparityProfile[] = "sensor_data";

xhmap::dds::ParticipantOptions ProbeParticipant(int domain, const char* name) {
  xhmap::dds::ParticipantOptions po;
  po.domain_id = domain;
  po.name = name;
  po.security = xhmap::dds::ResolveSecurity(xhmap::dds::ReadSecurityVariables(), {});
  return po;
}

int Publish(int domain, double rate_hz, double seconds, const std::string& scene_file, bool share) {
  const xhmap::scene::Scene scene(xhmap::scene::LoadSceneFile(scene_file));
  const xhmap::scene::Frame frame = scene.Render(0.0);
  xhmap::dds::Participant participant(ProbeParticipant(domain, "xhmap_latency_publisher"));
  // Shares memory with the readers of this host as the camera service does,
  // or (share false) sends through the transports as to any other reader.
  xhmap::dds::Writer<stereo_msgs::msg::dds_::DisparityImage_PubSubType> writer(
      participant, kDisparityTopic, kDisparityProfile,
      share ? xhmap::dds::kDisparityMaxSampleBytes : 0);
  if (!writer.WaitForReaders(2, std::chrono::seconds(20))) {
    std::fprintf(stderr, "latency probe: readers did not match\n");
    return 3;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  stereo_msgs::msg::dds_::DisparityImage_ m;
  const auto& c = scene.options().camera;
  m.header().frame_id("stereo_left");
  m.image().width(static_cast<uint32_t>(c.width));
  m.image().height(static_cast<uint32_t>(c.height));
  m.image().encoding("32FC1");
  m.image().step(static_cast<uint32_t>(4 * c.width));
  m.image().data().resize(static_cast<std::size_t>(4) * c.width * c.height);
  for (int v = 0; v < c.height; ++v) {
    std::memcpy(m.image().data().data() + static_cast<std::size_t>(v) * 4 * c.width,
                frame.disparity.ptr<float>(v), static_cast<std::size_t>(4) * c.width);
  }
  m.f(static_cast<float>(c.focal_px));
  m.t(static_cast<float>(c.baseline_m));
  m.max_disparity(64.0f);
  m.delta_d(0.0625f);
  const auto start = std::chrono::steady_clock::now();
  const auto period = rate_hz > 0 ? std::chrono::duration<double>(1.0 / rate_hz)
                                  : std::chrono::duration<double>(0.0);
  auto next = start;
  int sent = 0;
  while (std::chrono::steady_clock::now() - start < std::chrono::duration<double>(seconds)) {
    xhmap::service::SetStamp(m.header().stamp(), xhmap::service::WallTime());
    m.image().header(m.header());
    writer.Write(m);
    ++sent;
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    if (rate_hz > 0) std::this_thread::sleep_until(next);
  }
  std::printf("published %d frames in %.1f s (%.1f Hz)\n", sent, seconds, sent / seconds);
  return 0;
}

int Measure(int domain, double seconds) {
  xhmap::dds::Participant participant(ProbeParticipant(domain, "xhmap_latency_measure"));
  xhmap::dds::ReaderLimits raw_limits;
  raw_limits.share_memory = true;  // as the obstacle service's reader
  xhmap::dds::Reader<stereo_msgs::msg::dds_::DisparityImage_PubSubType> raw(
      participant, kDisparityTopic, kDisparityProfile, raw_limits);
  xhmap::dds::Reader<nav_msgs::msg::dds_::OccupancyGrid_PubSubType> grids(
      participant, "rt/obstacles/grid", "map");
  stereo_msgs::msg::dds_::DisparityImage_ d;
  nav_msgs::msg::dds_::OccupancyGrid_ g;
  std::vector<double> raw_ms, grid_ms;
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(seconds));
  auto age_ms = [](const auto& stamp) {
    return 1e3 * (xhmap::service::WallTime() - (stamp.sec() + stamp.nanosec() * 1e-9));
  };
  // One thread per reader, so neither sample waits for the other's poll.
  std::thread raw_thread([&] {
    while (std::chrono::steady_clock::now() < end) {
      raw.Wait(std::chrono::milliseconds(50));
      while (raw.Take(d)) raw_ms.push_back(age_ms(d.header().stamp()));
    }
  });
  bool first = true;
  while (std::chrono::steady_clock::now() < end) {
    grids.Wait(std::chrono::milliseconds(50));
    while (grids.Take(g)) {
      if (first) {  // the transient-local copy of an older grid
        first = false;
        continue;
      }
      grid_ms.push_back(age_ms(g.header().stamp()));
    }
  }
  raw_thread.join();
  if (raw_ms.empty() || grid_ms.size() < 2) {
    std::printf("latency probe: too few samples (raw %zu, grid %zu)\n", raw_ms.size(),
                grid_ms.size());
    return 1;
  }
  const double raw_median = Percentile(raw_ms, 0.5), grid_median = Percentile(grid_ms, 0.5);
  std::printf("raw disparity  (DDS only):      median %.3f ms  p99 %.3f ms  (%zu frames)\n",
              raw_median, Percentile(raw_ms, 0.99), raw_ms.size());
  std::printf("disparity -> grid (service):    median %.3f ms  p99 %.3f ms  (%zu grids)\n",
              grid_median, Percentile(grid_ms, 0.99), grid_ms.size());
  std::printf("ratio grid/raw median = %.2f (target <= 3)\n", grid_median / raw_median);
  std::printf("grids received: %zu, raw frames received: %zu\n", grid_ms.size(), raw_ms.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string role;
  int domain = -1;
  double rate = 30.0, seconds = 10.0;
  std::string scene = "config/scenes/demo.yaml";
  CLI::App app(
      "publish: renders the scene as disparity maps at --rate; measure: the latency from a\n"
      "disparity map to the grid the obstacle service makes of it, and of the disparity\n"
      "alone.",
      "xhmap_latency_probe");
  app.add_option("ROLE", role, "publish or measure")
      ->required()
      ->check(CLI::IsMember({"publish", "measure"}));
  xhmap::program::AddDomainOption(app, &domain, "");
  app.add_option("--rate", rate, "disparity maps per second")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--seconds", seconds, "how long to publish or measure")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--scene", scene, "scene file to render")->capture_default_str();
  bool no_data_sharing = false;
  app.add_flag("--no-data-sharing", no_data_sharing,
               "publish: send through the transports only, as to readers that do not share "
               "memory");
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  try {
    return role == "publish" ? Publish(domain, rate, seconds, scene, !no_data_sharing)
                             : Measure(domain, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "latency probe: %s\n", e.what());
    return 4;
  }
}
