#include "services/obstacle/obstacle_conversions.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace xhmap::obstacle {
namespace {

stereo_msgs::msg::dds_::DisparityImage_ GoodDisparity(unsigned w = 8, unsigned h = 4) {
  stereo_msgs::msg::dds_::DisparityImage_ m;
  m.header().stamp().sec(10);
  m.image().width(w);
  m.image().height(h);
  m.image().encoding("32FC1");
  m.image().step(4 * w);
  m.image().data().assign(4 * w * h, 0);
  const float d = 12.5f;
  std::memcpy(m.image().data().data() + 4 * (w + 1), &d, 4);  // pixel (1, 1)
  m.f(486.0f);
  m.t(0.12f);
  return m;
}

TEST(ViewDisparityTest, ViewsPixelsAndGeometry) {
  const auto m = GoodDisparity();
  cv::Mat view;
  geometry::StereoIntrinsics g;
  ASSERT_EQ(ViewDisparity(m, -1.0, -1.0, view, g), BadSample::kNone);
  EXPECT_EQ(view.type(), CV_32FC1);
  EXPECT_EQ(view.cols, 8);
  EXPECT_EQ(view.rows, 4);
  EXPECT_EQ(view.at<float>(1, 1), 12.5f);
  EXPECT_EQ(g.focal_px, 486.0);
  EXPECT_NEAR(g.baseline_m, 0.12, 1e-7);
  EXPECT_EQ(g.cx_px, 3.5);  // image centre
  EXPECT_EQ(g.cy_px, 1.5);
  ASSERT_EQ(ViewDisparity(m, 300.0, 200.0, view, g), BadSample::kNone);
  EXPECT_EQ(g.cx_px, 300.0);
}

TEST(ViewDisparityTest, FrameLimitsAreInclusive) {
  FrameLimits limits;
  limits.max_width_px = 8;
  limits.max_height_px = 4;
  cv::Mat view;
  geometry::StereoIntrinsics g;
  EXPECT_EQ(ViewDisparity(GoodDisparity(8, 4), -1, -1, view, g, limits), BadSample::kNone);
  EXPECT_EQ(ViewDisparity(GoodDisparity(9, 4), -1, -1, view, g, limits), BadSample::kDimensions);
  EXPECT_EQ(ViewDisparity(GoodDisparity(8, 5), -1, -1, view, g, limits), BadSample::kDimensions);
  // The defaults: 4096 x 4096.
  EXPECT_EQ(ViewDisparity(GoodDisparity(4096, 2), -1, -1, view, g), BadSample::kNone);
  EXPECT_EQ(ViewDisparity(GoodDisparity(4097, 2), -1, -1, view, g), BadSample::kDimensions);
  EXPECT_EQ(ViewDisparity(GoodDisparity(2, 4097), -1, -1, view, g), BadSample::kDimensions);
}

TEST(StampNotAheadTest, RefusesStampsBeyondTheAllowedSkew) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(1005);
  double s = 0.0;
  EXPECT_EQ(StampNotAhead(t, 1000.0, 5.0, s), BadSample::kNone);  // exactly at the bound
  EXPECT_EQ(s, 1005.0);
  t.nanosec(1000);
  EXPECT_EQ(StampNotAhead(t, 1000.0, 5.0, s), BadSample::kFutureStamp);
  t.sec(2147483647);
  EXPECT_EQ(StampNotAhead(t, 1000.0, 5.0, s), BadSample::kFutureStamp);
  t.sec(10);  // the past is fine: replayed data
  EXPECT_EQ(StampNotAhead(t, 1000.0, 5.0, s), BadSample::kNone);
  t.nanosec(1000000000u);
  EXPECT_EQ(StampNotAhead(t, 1000.0, 5.0, s), BadSample::kTimestamp);
  EXPECT_STREQ(ToString(BadSample::kFutureStamp), "future_stamp");
  EXPECT_STREQ(ToString(BadSample::kMalformed), "malformed");
}

TEST(ViewDisparityTest, RefusesEachKindOfBadSample) {
  cv::Mat view;
  geometry::StereoIntrinsics g;
  auto m = GoodDisparity();
  m.image().encoding("rgb8");
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kEncoding);
  m = GoodDisparity();
  m.image().is_bigendian(1);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kEncoding);
  m = GoodDisparity();
  m.image().width(100000);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kDimensions);
  m = GoodDisparity();
  m.image().step(3);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kDimensions);
  m = GoodDisparity();
  m.image().data().resize(10);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kDataSize);
  m = GoodDisparity();
  m.f(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kGeometry);
  m = GoodDisparity();
  m.t(0.0f);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kGeometry);
  m = GoodDisparity();
  m.header().stamp().nanosec(1000000000u);
  EXPECT_EQ(ViewDisparity(m, -1, -1, view, g), BadSample::kTimestamp);
}

// angular_velocity.x is the roll rate unless covariance[0] is -1 (none).
TEST(TiltFromImuTest, RollRateWhenTheMessageHasOne) {
  sensor_msgs::msg::dds_::Imu_ imu;
  imu.angular_velocity().x(0.25);
  imu.angular_velocity_covariance()[0] = 0.0;
  double rate = 0.0;
  ASSERT_TRUE(RollRateFromImu(imu, rate));
  EXPECT_EQ(rate, 0.25);
  imu.angular_velocity_covariance()[0] = -1.0;
  rate = 7.0;
  EXPECT_FALSE(RollRateFromImu(imu, rate));
  EXPECT_EQ(rate, 7.0);
  imu.angular_velocity_covariance()[0] = 0.0;
  imu.angular_velocity().x(std::nan(""));
  EXPECT_FALSE(RollRateFromImu(imu, rate));
}

TEST(TiltFromImuTest, ReadsRollPitchAndRefusesBadQuaternions) {
  sensor_msgs::msg::dds_::Imu_ imu;
  // 0.1 rad roll about x.
  imu.orientation().x(std::sin(0.05));
  imu.orientation().w(std::cos(0.05));
  geometry::RollPitch t;
  ASSERT_EQ(TiltFromImu(imu, t), BadSample::kNone);
  EXPECT_NEAR(t.roll_rad, 0.1, 1e-12);
  EXPECT_NEAR(t.pitch_rad, 0.0, 1e-12);
  imu.orientation().w(std::numeric_limits<double>::infinity());
  EXPECT_EQ(TiltFromImu(imu, t), BadSample::kOrientation);
  imu.orientation().x(0);
  imu.orientation().w(0);
  EXPECT_EQ(TiltFromImu(imu, t), BadSample::kOrientation);
}

TEST(ToObstacleArrayMessageTest, PublishesConfirmedTracksOnly) {
  std::vector<tracking::TrackedObstacle> tracks(2);
  tracks[0].id = 4;
  tracks[0].confirmed = true;
  tracks[0].position_m = Eigen::Vector2d(2.0, -0.5);
  tracks[0].position_covariance_m2 << 0.01, 0.002, 0.002, 0.04;
  tracks[0].velocity_mps = Eigen::Vector2d(0.1, 0.2);
  tracks[0].width_m = 0.4;
  tracks[0].depth_m = 0.3;
  tracks[0].detection_count = 9;
  tracks[0].age_s = 1.5;
  tracks[1].id = 5;  // tentative
  std_msgs::msg::dds_::Header_ header;
  header.frame_id("base_link");
  xhmap_msgs::msg::dds_::ObstacleArray_ out;
  ToObstacleArrayMessage(tracks, header, out);
  ASSERT_EQ(out.obstacles().size(), 1u);
  const auto& o = out.obstacles()[0];
  EXPECT_EQ(o.id(), 4u);
  EXPECT_EQ(o.position().x(), 2.0);
  EXPECT_EQ(o.position().y(), -0.5);
  EXPECT_EQ(o.position_covariance()[0], 0.01);
  EXPECT_EQ(o.position_covariance()[1], 0.002);
  EXPECT_EQ(o.position_covariance()[4], 0.04);
  EXPECT_EQ(o.position_covariance()[8], -1.0);
  EXPECT_EQ(o.velocity().y(), 0.2);
  EXPECT_EQ(o.size().x(), 0.3);
  EXPECT_EQ(o.size().y(), 0.4);
  EXPECT_EQ(o.detection_count(), 9u);
  EXPECT_EQ(o.age(), 1.5);
  EXPECT_EQ(out.header().frame_id(), "base_link");
}

// Writes float pixels 'values' into row 0 of a 32FC1 message.
void SetRow0(stereo_msgs::msg::dds_::DisparityImage_& m, const std::vector<float>& values) {
  std::memcpy(m.image().data().data(), values.data(), 4 * values.size());
}

TEST(DropBelowMinDisparityTest, MinIsValidJustBelowIsNot) {
  auto m = GoodDisparity();
  const float min = 0.0625f;  // what our camera states for min_disparity 0
  SetRow0(m, {min, std::nextafter(min, 0.0f), 0.0f, 40.0f, -1.0f, 63.0f});
  m.min_disparity(min);
  cv::Mat view;
  geometry::StereoIntrinsics g;
  ASSERT_EQ(ViewDisparity(m, -1.0, -1.0, view, g), BadSample::kNone);
  EXPECT_TRUE(DropBelowMinDisparity(m.min_disparity(), 0.0, view));
  EXPECT_EQ(view.at<float>(0, 0), min);
  EXPECT_EQ(view.at<float>(0, 1), 0.0f);
  EXPECT_EQ(view.at<float>(0, 2), 0.0f);
  EXPECT_EQ(view.at<float>(0, 3), 40.0f);
  EXPECT_EQ(view.at<float>(0, 4), 0.0f);
  EXPECT_EQ(view.at<float>(0, 5), 63.0f);
  EXPECT_EQ(view.at<float>(1, 1), 12.5f);  // untouched elsewhere
}

// A stereo_image_proc-style producer: min_disparity 16 and "no match"
// written as min - 1 = 15, a positive value the pipeline would count.
TEST(DropBelowMinDisparityTest, ForeignNoMatchAboveZeroIsDropped) {
  auto m = GoodDisparity();
  m.min_disparity(16.0f);
  m.max_disparity(79.0f);
  SetRow0(m, {15.0f, 15.9375f, 16.0f, 16.0625f, 30.0f});
  cv::Mat view;
  geometry::StereoIntrinsics g;
  ASSERT_EQ(ViewDisparity(m, -1.0, -1.0, view, g), BadSample::kNone);
  EXPECT_TRUE(DropBelowMinDisparity(m.min_disparity(), 0.0, view));
  EXPECT_EQ(view.at<float>(0, 0), 0.0f);
  EXPECT_EQ(view.at<float>(0, 1), 0.0f);
  EXPECT_EQ(view.at<float>(0, 2), 16.0f);
  EXPECT_EQ(view.at<float>(0, 3), 16.0625f);
  EXPECT_EQ(view.at<float>(0, 4), 30.0f);
  EXPECT_EQ(view.at<float>(1, 1), 0.0f);  // 12.5 < 16: invalid too
}

TEST(DropBelowMinDisparityTest, IntegerDisparities) {
  cv::Mat view = (cv::Mat_<std::uint8_t>(1, 5) << 0, 8, 9, 10, 255);
  EXPECT_TRUE(DropBelowMinDisparity(9.0f, 0.0, view));
  EXPECT_EQ(view.at<std::uint8_t>(0, 1), 0);
  EXPECT_EQ(view.at<std::uint8_t>(0, 2), 9);
  EXPECT_EQ(view.at<std::uint8_t>(0, 3), 10);
  EXPECT_EQ(view.at<std::uint8_t>(0, 4), 255);
  // A fractional min: 9 < 9.5 is invalid, 10 is valid.
  view = (cv::Mat_<std::uint8_t>(1, 2) << 9, 10);
  EXPECT_TRUE(DropBelowMinDisparity(9.5f, 0.0, view));
  EXPECT_EQ(view.at<std::uint8_t>(0, 0), 0);
  EXPECT_EQ(view.at<std::uint8_t>(0, 1), 10);
}

TEST(DropBelowMinDisparityTest, NoPassWithoutAPositiveFiniteMin) {
  for (const float min : {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
    cv::Mat view = (cv::Mat_<float>(1, 2) << 0.01f, 5.0f);
    EXPECT_FALSE(DropBelowMinDisparity(min, -3.0, view)) << min;
    EXPECT_EQ(view.at<float>(0, 0), 0.01f);
    EXPECT_EQ(view.at<float>(0, 1), 5.0f);
  }
}

// Below the lowest disparity the pipeline counts nothing below min matters:
// the pass runs only when min is above it.
TEST(DropBelowMinDisparityTest, RunsOnlyWhenMinIsAboveWhatIsCounted) {
  cv::Mat view = (cv::Mat_<float>(1, 2) << 8.0f, 9.0f);
  EXPECT_FALSE(DropBelowMinDisparity(8.5f, 8.5, view));
  EXPECT_EQ(view.at<float>(0, 0), 8.0f);
  EXPECT_TRUE(DropBelowMinDisparity(std::nextafter(8.5f, 9.0f), 8.5, view));
  EXPECT_EQ(view.at<float>(0, 0), 0.0f);
  EXPECT_EQ(view.at<float>(0, 1), 9.0f);
}

}  // namespace
}  // namespace xhmap::obstacle
