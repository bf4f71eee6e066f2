// The Fast DDS side of the two-process and cross-vendor tests: publishes or
// receives the deterministic grid and disparity of tests/interop/
// interop_pattern.h through the project's DDS layer, and checks every field.
//
//   xhmap_fastdds_peer MODE --domain N --topic T [--timeout S] [--count K]
//                      [--linger S] [--profiles FILE] [--transport NAME]
//   MODE: send-grid | recv-grid | send-disparity | recv-disparity
// Exit: 0 ok, 1 a field differs, 2 bad arguments, 3 timeout, 4 DDS error.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include "DisparityImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/participant.h"
#include "services/common/program/command_line.h"
#include "tests/interop/interop_pattern.h"

namespace {

using nav_msgs::msg::dds_::OccupancyGrid_;
using nav_msgs::msg::dds_::OccupancyGrid_PubSubType;
using stereo_msgs::msg::dds_::DisparityImage_;
using stereo_msgs::msg::dds_::DisparityImage_PubSubType;

struct Args {
  std::string mode;
  int domain = -1;
  std::string topic;
  double timeout_s = 20.0;
  int count = -1;       // send: 20 samples, receive: 1
  std::string corrupt;  // sender: spoil this field (data, image.data, f)
  double linger_s = 1.0;
  std::string profiles;
  std::string transport = "localhost";
};

constexpr int kExitMismatch = 1;
constexpr int kExitTimeout = 3;
constexpr int kExitDds = 4;

// First differing field, or "" when the sample matches the contract.
class Checker {
 public:
  template <typename A, typename B>
  void Equal(const std::string& field, const A& got, const B& expected) {
    if (!first_.empty() || got == expected) return;
    std::ostringstream s;
    s << field << ": expected " << +expected << ", got " << +got;
    first_ = s.str();
  }
  void Equal(const std::string& field, const std::string& got, const char* expected) {
    if (!first_.empty() || got == expected) return;
    first_ = field + ": expected '" + expected + "', got '" + got + "'";
  }
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

OccupancyGrid_ MakeGrid() {
  OccupancyGrid_ g;
  g.header().stamp().sec(XHMAP_INTEROP_GRID_STAMP_SEC);
  g.header().stamp().nanosec(XHMAP_INTEROP_GRID_STAMP_NANOSEC);
  g.header().frame_id(XHMAP_INTEROP_GRID_FRAME_ID);
  g.info().map_load_time().sec(XHMAP_INTEROP_GRID_LOAD_TIME_SEC);
  g.info().map_load_time().nanosec(XHMAP_INTEROP_GRID_LOAD_TIME_NANOSEC);
  g.info().resolution(XHMAP_INTEROP_GRID_RESOLUTION_M);
  g.info().width(XHMAP_INTEROP_GRID_WIDTH);
  g.info().height(XHMAP_INTEROP_GRID_HEIGHT);
  g.info().origin().position().x(XHMAP_INTEROP_GRID_ORIGIN_X_M);
  g.info().origin().position().y(XHMAP_INTEROP_GRID_ORIGIN_Y_M);
  g.info().origin().position().z(XHMAP_INTEROP_GRID_ORIGIN_Z_M);
  g.info().origin().orientation().x(XHMAP_INTEROP_GRID_ORIGIN_QX);
  g.info().origin().orientation().y(XHMAP_INTEROP_GRID_ORIGIN_QY);
  g.info().origin().orientation().z(XHMAP_INTEROP_GRID_ORIGIN_QZ);
  g.info().origin().orientation().w(XHMAP_INTEROP_GRID_ORIGIN_QW);
  g.data().resize(XHMAP_INTEROP_GRID_CELLS);
  for (uint32_t i = 0; i < XHMAP_INTEROP_GRID_CELLS; ++i) {
    g.data()[i] = static_cast<uint8_t>(xhmap_interop_grid_value(i));
  }
  return g;
}

std::string CheckGrid(const OccupancyGrid_& g) {
  Checker c;
  c.Equal("header.stamp.sec", g.header().stamp().sec(), XHMAP_INTEROP_GRID_STAMP_SEC);
  c.Equal("header.stamp.nanosec", g.header().stamp().nanosec(), XHMAP_INTEROP_GRID_STAMP_NANOSEC);
  c.Equal("header.frame_id", g.header().frame_id(), XHMAP_INTEROP_GRID_FRAME_ID);
  c.Equal("info.map_load_time.sec", g.info().map_load_time().sec(),
          XHMAP_INTEROP_GRID_LOAD_TIME_SEC);
  c.Equal("info.map_load_time.nanosec", g.info().map_load_time().nanosec(),
          XHMAP_INTEROP_GRID_LOAD_TIME_NANOSEC);
  c.Equal("info.resolution", g.info().resolution(), XHMAP_INTEROP_GRID_RESOLUTION_M);
  c.Equal("info.width", g.info().width(), XHMAP_INTEROP_GRID_WIDTH);
  c.Equal("info.height", g.info().height(), XHMAP_INTEROP_GRID_HEIGHT);
  c.Equal("info.origin.position.x", g.info().origin().position().x(),
          XHMAP_INTEROP_GRID_ORIGIN_X_M);
  c.Equal("info.origin.position.y", g.info().origin().position().y(),
          XHMAP_INTEROP_GRID_ORIGIN_Y_M);
  c.Equal("info.origin.position.z", g.info().origin().position().z(),
          XHMAP_INTEROP_GRID_ORIGIN_Z_M);
  c.Equal("info.origin.orientation.x", g.info().origin().orientation().x(),
          XHMAP_INTEROP_GRID_ORIGIN_QX);
  c.Equal("info.origin.orientation.y", g.info().origin().orientation().y(),
          XHMAP_INTEROP_GRID_ORIGIN_QY);
  c.Equal("info.origin.orientation.z", g.info().origin().orientation().z(),
          XHMAP_INTEROP_GRID_ORIGIN_QZ);
  c.Equal("info.origin.orientation.w", g.info().origin().orientation().w(),
          XHMAP_INTEROP_GRID_ORIGIN_QW);
  c.Equal("data.size", g.data().size(), XHMAP_INTEROP_GRID_CELLS);
  for (uint32_t i = 0; c.first().empty() && i < g.data().size(); ++i) {
    c.Equal("data[" + std::to_string(i) + "]", static_cast<int8_t>(g.data()[i]),
            xhmap_interop_grid_value(i));
  }
  return c.first();
}

template <typename Header>
void FillDisparityHeader(Header& h) {
  h.stamp().sec(XHMAP_INTEROP_DISPARITY_STAMP_SEC);
  h.stamp().nanosec(XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC);
  h.frame_id(XHMAP_INTEROP_DISPARITY_FRAME_ID);
}

DisparityImage_ MakeDisparity() {
  DisparityImage_ m;
  FillDisparityHeader(m.header());
  FillDisparityHeader(m.image().header());
  m.image().height(XHMAP_INTEROP_DISPARITY_HEIGHT);
  m.image().width(XHMAP_INTEROP_DISPARITY_WIDTH);
  m.image().encoding(XHMAP_INTEROP_DISPARITY_ENCODING);
  m.image().is_bigendian(XHMAP_INTEROP_DISPARITY_IS_BIGENDIAN);
  m.image().step(XHMAP_INTEROP_DISPARITY_STEP);
  m.image().data().resize(XHMAP_INTEROP_DISPARITY_DATA_BYTES);
  xhmap_interop_fill_disparity_data(m.image().data().data());
  m.f(XHMAP_INTEROP_DISPARITY_F_PX);
  m.t(XHMAP_INTEROP_DISPARITY_T_M);
  m.valid_window().x_offset(XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET);
  m.valid_window().y_offset(XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET);
  m.valid_window().height(XHMAP_INTEROP_DISPARITY_ROI_HEIGHT);
  m.valid_window().width(XHMAP_INTEROP_DISPARITY_ROI_WIDTH);
  m.valid_window().do_rectify(XHMAP_INTEROP_DISPARITY_ROI_DO_RECTIFY);
  m.min_disparity(XHMAP_INTEROP_DISPARITY_MIN_PX);
  m.max_disparity(XHMAP_INTEROP_DISPARITY_MAX_PX);
  m.delta_d(XHMAP_INTEROP_DISPARITY_DELTA_D_PX);
  return m;
}

template <typename Header>
void CheckDisparityHeader(Checker& c, const std::string& at, const Header& h) {
  c.Equal(at + ".stamp.sec", h.stamp().sec(), XHMAP_INTEROP_DISPARITY_STAMP_SEC);
  c.Equal(at + ".stamp.nanosec", h.stamp().nanosec(), XHMAP_INTEROP_DISPARITY_STAMP_NANOSEC);
  c.Equal(at + ".frame_id", h.frame_id(), XHMAP_INTEROP_DISPARITY_FRAME_ID);
}

std::string CheckDisparity(const DisparityImage_& m) {
  Checker c;
  CheckDisparityHeader(c, "header", m.header());
  CheckDisparityHeader(c, "image.header", m.image().header());
  c.Equal("image.height", m.image().height(), XHMAP_INTEROP_DISPARITY_HEIGHT);
  c.Equal("image.width", m.image().width(), XHMAP_INTEROP_DISPARITY_WIDTH);
  c.Equal("image.encoding", m.image().encoding(), XHMAP_INTEROP_DISPARITY_ENCODING);
  c.Equal("image.is_bigendian", m.image().is_bigendian(), XHMAP_INTEROP_DISPARITY_IS_BIGENDIAN);
  c.Equal("image.step", m.image().step(), XHMAP_INTEROP_DISPARITY_STEP);
  c.Equal("image.data.size", m.image().data().size(), XHMAP_INTEROP_DISPARITY_DATA_BYTES);
  c.Equal("f", m.f(), XHMAP_INTEROP_DISPARITY_F_PX);
  c.Equal("t", m.t(), XHMAP_INTEROP_DISPARITY_T_M);
  c.Equal("valid_window.x_offset", m.valid_window().x_offset(),
          XHMAP_INTEROP_DISPARITY_ROI_X_OFFSET);
  c.Equal("valid_window.y_offset", m.valid_window().y_offset(),
          XHMAP_INTEROP_DISPARITY_ROI_Y_OFFSET);
  c.Equal("valid_window.height", m.valid_window().height(), XHMAP_INTEROP_DISPARITY_ROI_HEIGHT);
  c.Equal("valid_window.width", m.valid_window().width(), XHMAP_INTEROP_DISPARITY_ROI_WIDTH);
  c.Equal("valid_window.do_rectify", m.valid_window().do_rectify(),
          static_cast<bool>(XHMAP_INTEROP_DISPARITY_ROI_DO_RECTIFY));
  c.Equal("min_disparity", m.min_disparity(), XHMAP_INTEROP_DISPARITY_MIN_PX);
  c.Equal("max_disparity", m.max_disparity(), XHMAP_INTEROP_DISPARITY_MAX_PX);
  c.Equal("delta_d", m.delta_d(), XHMAP_INTEROP_DISPARITY_DELTA_D_PX);
  if (c.first().empty()) {
    const uint8_t* data = m.image().data().data();
    for (uint32_t v = 0; c.first().empty() && v < XHMAP_INTEROP_DISPARITY_HEIGHT; ++v) {
      for (uint32_t u = 0; c.first().empty() && u < XHMAP_INTEROP_DISPARITY_WIDTH; ++u) {
        const float got =
            xhmap_interop_load_float_le(data + v * XHMAP_INTEROP_DISPARITY_STEP + u * 4u);
        // The field name is built only for a mismatch: this runs 307200 times.
        if (got != xhmap_interop_disparity_value(u, v)) {
          c.Equal("image.data(u=" + std::to_string(u) + ", v=" + std::to_string(v) + ")", got,
                  xhmap_interop_disparity_value(u, v));
        }
      }
    }
  }
  return c.first();
}

template <typename PubSubType>
int Send(xhmap::dds::Participant& participant, const Args& args, const std::string& profile,
         const typename PubSubType::type& sample) {
  xhmap::dds::Writer<PubSubType> writer(participant, args.topic, profile);
  const auto timeout = std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000));
  if (!writer.WaitForReaders(1, timeout)) {
    std::cerr << "no reader matched on " << args.topic << " within " << args.timeout_s << " s\n";
    return kExitTimeout;
  }
  for (int i = 0; i < args.count; ++i) {
    if (!writer.Write(sample)) return kExitDds;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cout << "SENT " << args.count << " on " << args.topic << std::endl;
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(args.linger_s * 1000)));
  return 0;
}

// Publishes without waiting for a reader, then stays alive so a reader that
// joins late can still receive the last sample (transient local).
template <typename PubSubType>
int SendAndLinger(xhmap::dds::Participant& participant, const Args& args,
                  const std::string& profile, const typename PubSubType::type& sample) {
  xhmap::dds::Writer<PubSubType> writer(participant, args.topic, profile);
  for (int i = 0; i < args.count; ++i) {
    if (!writer.Write(sample)) return kExitDds;
  }
  std::cout << "WROTE " << args.count << " on " << args.topic << std::endl;
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(args.linger_s * 1000)));
  return 0;
}

// Receives 'count' samples (1 for grids) and checks each. Prints READY once
// the reader exists, then OK with a summary, MISMATCH with the first wrong
// field, or TIMEOUT.
template <typename PubSubType, typename CheckFn, typename SummaryFn>
int Receive(xhmap::dds::Participant& participant, const Args& args, const std::string& profile,
            const char* what, int count, CheckFn check, SummaryFn summary) {
  xhmap::dds::Reader<PubSubType> reader(participant, args.topic, profile);
  std::cout << "READY " << what << " on " << args.topic << std::endl;
  typename PubSubType::type sample;
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000));
  while (std::chrono::steady_clock::now() < deadline) {
    reader.Wait(std::chrono::milliseconds(100));
    while (reader.Take(sample)) {
      const std::string mismatch = check(sample);
      if (!mismatch.empty()) {
        std::cout << "MISMATCH " << what << " " << mismatch << std::endl;
        return kExitMismatch;
      }
      if (++received >= count) {
        std::cout << "OK " << what << " " << summary(sample) << " (" << received << " received on "
                  << args.topic << ")" << std::endl;
        return 0;
      }
    }
  }
  const xhmap::dds::EventCounters& events = participant.events();
  std::cout << "TIMEOUT " << what << ": " << received << " of " << count << " received on "
            << args.topic << " within " << args.timeout_s << " s (malformed " << reader.malformed()
            << ", oversized " << reader.oversized() << ", lost " << events.samples_lost.load()
            << ", rejected " << events.samples_rejected.load() << ", matched writers "
            << reader.matched_writers() << ")" << std::endl;
  return kExitTimeout;
}

// Hostile samples for the obstacle service: every kind of malformed
// DisparityImage and Imu, written 'count' rounds at 20 Hz.
int SendBad(xhmap::dds::Participant& participant, const Args& args) {
  xhmap::dds::Writer<DisparityImage_PubSubType> disparity(participant, args.topic, "sensor_data");
  xhmap::dds::Writer<sensor_msgs::msg::dds_::Imu_PubSubType> imu(participant, "rt/tilt/imu",
                                                                 "sensor_data");
  const auto timeout = std::chrono::milliseconds(static_cast<int>(args.timeout_s * 1000));
  if (!disparity.WaitForReaders(1, timeout)) {
    std::cout << "TIMEOUT no reader on " << args.topic << std::endl;
    return kExitTimeout;
  }
  const double nan = std::nan("");
  int sent = 0;
  for (int round = 0; round < args.count; ++round) {
    DisparityImage_ m = MakeDisparity();
    m.image().encoding("rgb8");  // wrong encoding
    disparity.Write(m);
    m = MakeDisparity();
    m.image().width(100000);  // absurd dimensions
    disparity.Write(m);
    m = MakeDisparity();
    m.image().data().resize(1000);  // shorter than step * height
    disparity.Write(m);
    m = MakeDisparity();
    m.f(static_cast<float>(nan));  // NaN focal length
    disparity.Write(m);
    m = MakeDisparity();
    m.t(0.0f);  // zero baseline
    disparity.Write(m);
    m = MakeDisparity();
    m.header().stamp().nanosec(2000000000u);  // not a time
    disparity.Write(m);
    sensor_msgs::msg::dds_::Imu_ q;
    q.header().stamp().sec(1);
    q.orientation().w(nan);  // NaN quaternion
    imu.Write(q);
    q.orientation().w(0.0);  // zero quaternion
    imu.Write(q);
    sent += 8;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::cout << "SENT-BAD " << sent << " on " << args.topic << " and rt/tilt/imu" << std::endl;
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(args.linger_s * 1000)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  CLI::App app(
      "A Fast DDS peer for the cross-vendor tests: sends or receives the contract's grid and\n"
      "disparity samples and checks them field by field (send-bad: hostile samples).\n"
      "Exit: 0 done, 1 a sample differs from the contract, 2 bad arguments, 3 timeout,\n"
      "4 a DDS error.",
      "xhmap_fastdds_peer");
  app.add_option("MODE", args.mode, "what to do")
      ->required()
      ->check(CLI::IsMember(
          {"send-grid", "recv-grid", "send-disparity", "recv-disparity", "send-bad"}));
  xhmap::program::AddDomainOption(app, &args.domain, "");
  app.add_option("--topic", args.topic, "DDS topic name")->required();
  app.add_option("--timeout", args.timeout_s, "seconds to wait for a match or a sample")
      ->check(xhmap::program::Positive())
      ->capture_default_str();
  app.add_option("--count", args.count, "samples to send (default 20) or receive (default 1)")
      ->check(xhmap::program::AtLeast(0));
  app.add_option("--corrupt", args.corrupt, "sender: spoil this field")
      ->check(CLI::IsMember({"data", "image.data", "f"}));
  app.add_option("--linger", args.linger_s, "seconds a sender stays after its last sample")
      ->check(xhmap::program::NonNegative())
      ->capture_default_str();
  xhmap::program::AddProfilesOption(app, &args.profiles);
  xhmap::program::AddTransportOption(app, &args.transport);
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  const bool sending = args.mode.rfind("send-", 0) == 0;
  if (args.count < 0) args.count = sending ? 20 : 1;

  try {
    xhmap::dds::ParticipantOptions options;
    options.domain_id = args.domain;
    options.transport_profile = args.transport;
    options.profiles_file = args.profiles;
    options.name = "xhmap_fastdds_peer";
    options.security = xhmap::dds::ResolveSecurity(xhmap::dds::ReadSecurityVariables(), {});
    xhmap::dds::Participant participant(options);
    if (args.mode == "send-grid") {
      OccupancyGrid_ grid = MakeGrid();
      if (args.corrupt == "data") grid.data()[XHMAP_INTEROP_GRID_CELLS / 2] ^= 0x01;
      return SendAndLinger<OccupancyGrid_PubSubType>(participant, args, "map", grid);
    }
    if (args.mode == "recv-grid") {
      return Receive<OccupancyGrid_PubSubType>(
          participant, args, "map", "OccupancyGrid", 1, CheckGrid, [](const OccupancyGrid_& g) {
            return std::to_string(g.info().width()) + "x" + std::to_string(g.info().height());
          });
    }
    if (args.mode == "send-disparity") {
      DisparityImage_ disparity = MakeDisparity();
      if (args.corrupt == "image.data") disparity.image().data()[4 * 1000 + 1] ^= 0x01;
      if (args.corrupt == "f") disparity.f(disparity.f() + 1.0f);
      return Send<DisparityImage_PubSubType>(participant, args, "sensor_data", disparity);
    }
    if (args.mode == "recv-disparity") {
      return Receive<DisparityImage_PubSubType>(
          participant, args, "sensor_data", "DisparityImage", args.count, CheckDisparity,
          [](const DisparityImage_& m) {
            return std::to_string(m.image().width()) + "x" + std::to_string(m.image().height()) +
                   " " + m.image().encoding();
          });
    }
    return SendBad(participant, args);
  } catch (const std::exception& e) {
    std::cerr << "xhmap_fastdds_peer: " << e.what() << "\n";
    return kExitDds;
  }
}
