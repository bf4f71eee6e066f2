#include "clients/python/native/listener_conversions.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::listener {
namespace {

constexpr double kPrecision = 1e-12;

template <typename Header>
void SetHeader(Header& h, int32_t sec, uint32_t nanosec, const std::string& frame_id) {
  h.stamp().sec(sec);
  h.stamp().nanosec(nanosec);
  h.frame_id(frame_id);
}

// Sets a geometry_msgs Point or Vector3, or the first three of a Quaternion.
template <typename Xyz>
void SetXyz(Xyz& p, double x, double y, double z) {
  p.x(x);
  p.y(y);
  p.z(z);
}

template <typename Quaternion>
void SetXyzw(Quaternion& q, double x, double y, double z, double w) {
  SetXyz(q, x, y, z);
  q.w(w);
}

template <typename FlatHeader>
void ExpectHeader(const FlatHeader& h, int32_t sec, uint32_t nanosec, const char* frame_id) {
  EXPECT_EQ(h.stamp.sec, sec);
  EXPECT_EQ(h.stamp.nanosec, nanosec);
  EXPECT_STREQ(h.frame_id, frame_id);
}

diagnostic_msgs::msg::dds_::DiagnosticStatus_ Status(
    uint8_t level, const std::string& name, const std::string& message,
    const std::string& hardware_id,
    const std::vector<std::pair<std::string, std::string>>& values) {
  diagnostic_msgs::msg::dds_::DiagnosticStatus_ status;
  status.level(level);
  status.name(name);
  status.message(message);
  status.hardware_id(hardware_id);
  for (const auto& [key, value] : values) {
    diagnostic_msgs::msg::dds_::KeyValue_ kv;
    kv.key(key);
    kv.value(value);
    status.values().push_back(kv);
  }
  return status;
}

// Each element of a flattened vector near its expected value; 'what' names
// the field in a failure.
template <std::size_t N>
void ExpectNear(const double (&actual)[N], const std::array<double, N>& expected,
                const char* what) {
  for (std::size_t i = 0; i < N; ++i) {
    EXPECT_NEAR(actual[i], expected[i], kPrecision) << what << "[" << i << "]";
  }
}

TEST(ListenerConversionsTest, GridCopiesEveryFieldAndBorrowsTheCells) {
  GridSample s;
  auto& m = s.message;
  SetHeader(m.header(), 1234, 567890u, "base_link");
  m.info().map_load_time().sec(1200);
  m.info().map_load_time().nanosec(7u);
  m.info().resolution(0.05f);
  m.info().width(3);
  m.info().height(2);
  SetXyz(m.info().origin().position(), -0.5, -0.6, 0.25);
  SetXyzw(m.info().origin().orientation(), 0.1, 0.2, 0.3, 0.9);
  m.data() = {static_cast<uint8_t>(-1), 0, 1, 50, 100, static_cast<uint8_t>(-1)};
  Flatten(s);
  const xhmap_listener_grid& v = s.view;
  ExpectHeader(v.header, 1234, 567890u, "base_link");
  EXPECT_EQ(v.map_load_time.sec, 1200);
  EXPECT_EQ(v.map_load_time.nanosec, 7u);
  EXPECT_EQ(v.resolution_m, 0.05f);
  EXPECT_EQ(v.width, 3u);
  EXPECT_EQ(v.height, 2u);
  ExpectNear(v.origin_position_m, {-0.5, -0.6, 0.25}, "origin_position_m");
  ExpectNear(v.origin_orientation, {0.1, 0.2, 0.3, 0.9}, "origin_orientation");
  ASSERT_EQ(v.data_size, 6u);
  EXPECT_EQ(v.data[0], -1);
  EXPECT_EQ(v.data[1], 0);
  EXPECT_EQ(v.data[3], 50);
  EXPECT_EQ(v.data[4], 100);
  EXPECT_EQ(v.data[5], -1);
  EXPECT_EQ(static_cast<const void*>(v.data), static_cast<const void*>(m.data().data()));
}

TEST(ListenerConversionsTest, TracksCopyEachObstacle) {
  TracksSample s;
  SetHeader(s.message.header(), 10, 20u, "base_link");
  s.message.obstacles().resize(2);
  auto& o = s.message.obstacles()[1];
  o.id(42);
  o.detection_count(7);
  SetXyz(o.position(), 2.0, -0.5, 0.1);
  for (int i = 0; i < 9; ++i) {
    o.position_covariance()[i] = 0.01 * (i + 1);
    o.velocity_covariance()[i] = -0.02 * (i + 1);
  }
  SetXyz(o.velocity(), 0.3, -0.4, 0.5);
  SetXyz(o.size(), 0.6, 0.7, 0.8);
  o.age(3.5);
  Flatten(s);
  ExpectHeader(s.view.header, 10, 20u, "base_link");
  ASSERT_EQ(s.view.obstacle_count, 2u);
  const xhmap_listener_obstacle& f = s.view.obstacles[1];
  EXPECT_EQ(f.id, 42u);
  EXPECT_EQ(f.detection_count, 7u);
  ExpectNear(f.position_m, {2.0, -0.5, 0.1}, "position_m");
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(f.position_covariance[i], 0.01 * (i + 1), kPrecision) << i;
    EXPECT_NEAR(f.velocity_covariance[i], -0.02 * (i + 1), kPrecision) << i;
  }
  ExpectNear(f.velocity_mps, {0.3, -0.4, 0.5}, "velocity_mps");
  ExpectNear(f.size_m, {0.6, 0.7, 0.8}, "size_m");
  EXPECT_NEAR(f.age_s, 3.5, kPrecision);
  EXPECT_EQ(s.view.obstacles[0].id, 0u);
}

TEST(ListenerConversionsTest, TracksShrinkWhenFewerObstaclesArrive) {
  TracksSample s;
  s.message.obstacles().resize(3);
  Flatten(s);
  EXPECT_EQ(s.view.obstacle_count, 3u);
  s.message.obstacles().clear();
  Flatten(s);
  EXPECT_EQ(s.view.obstacle_count, 0u);
}

TEST(ListenerConversionsTest, DiagnosticsKeepEachStatusWithItsOwnValues) {
  DiagnosticsSample s;
  SetHeader(s.message.header(), 5, 6u, "");
  s.message.status() = {Status(1, "xhmap_tilt", "samples refused", "tilt/simulated",
                               {{"rate_hz", "50"}, {"published", "1000"}}),
                        Status(3, "xhmap_camera", "", "", {{"frames", "12"}})};
  Flatten(s);
  ExpectHeader(s.view.header, 5, 6u, "");
  ASSERT_EQ(s.view.status_count, 2u);
  const auto& fa = s.view.status[0];
  EXPECT_EQ(fa.level, 1);
  EXPECT_STREQ(fa.name, "xhmap_tilt");
  EXPECT_STREQ(fa.message, "samples refused");
  EXPECT_STREQ(fa.hardware_id, "tilt/simulated");
  ASSERT_EQ(fa.value_count, 2u);
  EXPECT_STREQ(fa.values[0].key, "rate_hz");
  EXPECT_STREQ(fa.values[0].value, "50");
  EXPECT_STREQ(fa.values[1].key, "published");
  EXPECT_STREQ(fa.values[1].value, "1000");
  const auto& fb = s.view.status[1];
  EXPECT_EQ(fb.level, 3);
  EXPECT_STREQ(fb.name, "xhmap_camera");
  EXPECT_STREQ(fb.message, "");
  ASSERT_EQ(fb.value_count, 1u);
  EXPECT_STREQ(fb.values[0].key, "frames");
  EXPECT_STREQ(fb.values[0].value, "12");
}

TEST(ListenerConversionsTest, ImuCopiesQuaternionVectorsAndCovariances) {
  ImuSample s;
  auto& m = s.message;
  SetHeader(m.header(), 7, 8u, "base_link");
  SetXyzw(m.orientation(), 0.01, 0.05, -0.02, 0.998);
  for (int i = 0; i < 9; ++i) {
    m.orientation_covariance()[i] = i + 0.5;
    m.angular_velocity_covariance()[i] = -(i + 0.25);
    m.linear_acceleration_covariance()[i] = 10.0 * i;
  }
  SetXyz(m.angular_velocity(), 0.1, 0.2, 0.3);
  SetXyz(m.linear_acceleration(), -0.98, 0.0, 9.76);
  Flatten(s);
  const xhmap_listener_imu& v = s.view;
  ExpectHeader(v.header, 7, 8u, "base_link");
  ExpectNear(v.orientation, {0.01, 0.05, -0.02, 0.998}, "orientation");
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(v.orientation_covariance[i], i + 0.5, kPrecision) << i;
    EXPECT_NEAR(v.angular_velocity_covariance[i], -(i + 0.25), kPrecision) << i;
    EXPECT_NEAR(v.linear_acceleration_covariance[i], 10.0 * i, kPrecision) << i;
  }
  ExpectNear(v.angular_velocity_radps, {0.1, 0.2, 0.3}, "angular_velocity_radps");
  ExpectNear(v.linear_acceleration_mps2, {-0.98, 0.0, 9.76}, "linear_acceleration_mps2");
}

}  // namespace
}  // namespace xhmap::listener
