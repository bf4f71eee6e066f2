// Loads the media module the way xhmap-camera does (it is built next to this
// test) and opens file and device sources through it. This test links no
// source code of xhmap_stereo_media: every source below comes from the module.
#include "services/camera/media_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/camera/stereo/stereo_test_util.h"
#include "services/common/disparity_io/disparity_io.h"
#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::camera {
namespace {

constexpr double kPrecision = 1e-9;

std::string LoadError(const std::string& path) {
  return xhmap::testing::ErrorOf<MediaModuleError>([&] { LoadMediaModule(path); });
}

TEST(MediaModuleTest, IsFoundNextToTheProgram) {
  const std::vector<std::string> candidates = MediaModuleCandidates();
  ASSERT_EQ(candidates.size(), 2u);
  EXPECT_EQ(std::filesystem::path(candidates[0]), std::filesystem::path(XHMAP_CAMERA_MEDIA_MODULE));
  // The install layout: bin/xhmap-camera and lib/.../xhmap/<module>.
  EXPECT_NE(candidates[1].find("/xhmap/"), std::string::npos) << candidates[1];
  const stereo::MediaSources& media = LoadMediaModule();
  EXPECT_NE(media.open_image_pairs, nullptr);
  EXPECT_NE(media.open_video, nullptr);
  EXPECT_NE(media.open_disparity_replay, nullptr);
  EXPECT_EQ(&LoadMediaModule(), &media);  // loaded once
}

TEST(MediaModuleTest, ReadsImagePairs) {
  const xhmap::testing::TempDir dir("module_pairs");
  for (int i = 0; i < 2; ++i) {
    cv::imwrite(dir.File("left_" + std::to_string(i) + ".png"),
                cv::Mat(6, 8, CV_8UC1, cv::Scalar(10 + i)));
    cv::imwrite(dir.File("right_" + std::to_string(i) + ".png"),
                cv::Mat(6, 8, CV_8UC1, cv::Scalar(100 + i)));
  }
  stereo::ImagePairSourceOptions o;
  o.left.pattern = dir.File("left_%d.png");
  o.right.pattern = dir.File("right_%d.png");
  o.rate_hz = 4.0;
  const auto source = LoadMediaModule().open_image_pairs(o);
  stereo::StereoFrame frame;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(source->Next(&frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.time_s, 0.25 * i, kPrecision);
    ASSERT_EQ(frame.left.type(), CV_8UC1);
    EXPECT_EQ(frame.left.size(), cv::Size(8, 6));
    EXPECT_EQ(frame.left.at<std::uint8_t>(3, 4), 10 + i);
    EXPECT_EQ(frame.right.at<std::uint8_t>(3, 4), 100 + i);
  }
  EXPECT_FALSE(source->Next(&frame));
  EXPECT_NE(source->Describe().find("left_%d.png"), std::string::npos) << source->Describe();
}

TEST(MediaModuleTest, ReplaysDisparityFiles) {
  const xhmap::testing::TempDir dir("module_replay");
  cv::Mat disparity(6, 8, CV_32FC1, cv::Scalar(0.0f));
  disparity.at<float>(2, 3) = 7.5f;
  io::WriteDisparity(dir.File("d_0.png"), disparity);  // KITTI: 1/256 px steps
  stereo::DisparityReplayOptions o;
  o.files.pattern = dir.File("d_%d.png");
  const auto source = LoadMediaModule().open_disparity_replay(o);
  EXPECT_NEAR(source->disparity_step_px(), 1.0 / 256.0, kPrecision);
  stereo::StereoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  ASSERT_EQ(frame.disparity.type(), CV_32FC1);
  EXPECT_NEAR(frame.disparity.at<float>(2, 3), 7.5, kPrecision);
  EXPECT_NEAR(frame.disparity.at<float>(0, 0), 0.0, kPrecision);
  EXPECT_FALSE(frame.has_pair());
}

TEST(MediaModuleTest, ErrorsCrossTheModuleWithTheirTypes) {
  stereo::VideoSourceOptions video;
  video.layout = stereo::VideoLayout::kSideBySide;
  video.left_device = "/nonexistent/xhmap_camera_video";
  EXPECT_THROW(LoadMediaModule().open_video(video), stereo::SourceError);
  video.width = 641;  // odd side-by-side width
  EXPECT_THROW(LoadMediaModule().open_video(video), std::invalid_argument);
  stereo::DisparityReplayOptions replay;
  replay.files.pattern = "/nonexistent/disp_%06d.pfm";
  EXPECT_THROW(LoadMediaModule().open_disparity_replay(replay), stereo::SourceError);
}

TEST(MediaModuleTest, RefusesFilesThatAreNotTheModule) {
  EXPECT_NE(LoadError("/nonexistent/xhmap_camera_media.so").find("cannot load the media module"),
            std::string::npos);
  const xhmap::testing::TempDir dir("module_broken");
  std::ofstream(dir.File("broken.so")) << "not a shared object\n";
  const std::string broken = LoadError(dir.File("broken.so"));
  EXPECT_NE(broken.find(dir.File("broken.so")), std::string::npos) << broken;
  // A real shared object without the entry point.
  EXPECT_NE(LoadError("libm.so.6").find("is not the camera's media module"), std::string::npos);
}

TEST(MediaModuleTest, RefusesAProgramOfAnotherInterface) {
  void* handle = dlopen(XHMAP_CAMERA_MEDIA_MODULE, RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(handle, nullptr) << dlerror();
  const auto entry = reinterpret_cast<MediaModuleEntry>(dlsym(handle, kMediaModuleEntryName));
  ASSERT_NE(entry, nullptr);
  EXPECT_NE(entry(&kMediaModuleAbi), nullptr);
  MediaModuleAbi other = kMediaModuleAbi;
  other.version += 1;
  EXPECT_EQ(entry(&other), nullptr);
  other = kMediaModuleAbi;
  other.video_options_size += 8;
  EXPECT_EQ(entry(&other), nullptr);
  EXPECT_EQ(entry(nullptr), nullptr);
  dlclose(handle);
}

}  // namespace
}  // namespace xhmap::camera
