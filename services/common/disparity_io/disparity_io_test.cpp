#include "services/common/disparity_io/disparity_io.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/common/testing/temp_dir.h"
#include "services/common/testing/text_assertions.h"

namespace xhmap::io {
namespace {

using xhmap::testing::Contains;

constexpr double kPrecision = 1e-6;

class DisparityIoTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.File(name); }

  // A small disparity map with fractional, zero and large values.
  static cv::Mat Sample() {
    cv::Mat d(3, 4, CV_32FC1);
    const float values[12] = {0.0f, 1.5f,   2.25f, 17.0f,   //
                              4.0f, 100.5f, 0.0f,  63.75f,  //
                              8.0f, 9.125f, 200.f, 254.0f};
    std::memcpy(d.data, values, sizeof(values));
    return d;
  }

  xhmap::testing::TempDir dir_{"disparity_io"};
};

void ExpectNear(const cv::Mat& a, const cv::Mat& b, double tolerance) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), CV_32FC1);
  ASSERT_EQ(b.type(), CV_32FC1);
  for (int r = 0; r < a.rows; ++r) {
    for (int c = 0; c < a.cols; ++c) {
      EXPECT_NEAR(a.at<float>(r, c), b.at<float>(r, c), tolerance)
          << "at row " << r << " col " << c;
    }
  }
}

// Writes a PFM by hand so the reader is checked against the format itself,
// not against our writer.
void WriteHandPfm(const std::string& path, int width, int height, const float* top_down,
                  bool little_endian) {
  std::ofstream out(path, std::ios::binary);
  out << "Pf\n" << width << " " << height << "\n" << (little_endian ? "-1.0" : "1.0") << "\n";
  for (int r = height - 1; r >= 0; --r) {
    for (int c = 0; c < width; ++c) {
      unsigned char b[4];
      std::memcpy(b, &top_down[r * width + c], 4);
      std::uint32_t bits = 0;
      std::memcpy(&bits, &top_down[r * width + c], 4);
      for (int i = 0; i < 4; ++i) {
        const int shift = little_endian ? 8 * i : 8 * (3 - i);
        b[i] = static_cast<unsigned char>((bits >> shift) & 0xffu);
      }
      out.write(reinterpret_cast<const char*>(b), 4);
    }
  }
}

TEST_F(DisparityIoTest, PfmRoundTripIsExact) {
  const cv::Mat d = Sample();
  WriteDisparity(Path("d.pfm"), d);
  ExpectNear(ReadDisparity(Path("d.pfm")), d, 0.0);
}

TEST_F(DisparityIoTest, PfmReadsBothByteOrdersBottomToTop) {
  const float top_down[6] = {1.0f, 2.0f, 3.0f, 4.5f, 5.0f, 6.0f};  // 3 wide, 2 high
  for (const bool little : {true, false}) {
    const std::string path = Path(little ? "le.pfm" : "be.pfm");
    WriteHandPfm(path, 3, 2, top_down, little);
    const cv::Mat d = ReadDisparity(path);
    ASSERT_EQ(d.rows, 2);
    ASSERT_EQ(d.cols, 3);
    EXPECT_NEAR(d.at<float>(0, 0), 1.0, kPrecision) << (little ? "little" : "big");
    EXPECT_NEAR(d.at<float>(0, 2), 3.0, kPrecision);
    EXPECT_NEAR(d.at<float>(1, 0), 4.5, kPrecision);
    EXPECT_NEAR(d.at<float>(1, 2), 6.0, kPrecision);
  }
}

TEST_F(DisparityIoTest, PfmInvalidValuesBecomeZero) {
  const float inf = std::numeric_limits<float>::infinity();
  const float top_down[4] = {inf, std::numeric_limits<float>::quiet_NaN(), -3.0f, 7.0f};
  WriteHandPfm(Path("bad.pfm"), 2, 2, top_down, true);
  const cv::Mat d = ReadDisparity(Path("bad.pfm"));
  EXPECT_EQ(d.at<float>(0, 0), 0.0f);
  EXPECT_EQ(d.at<float>(0, 1), 0.0f);
  EXPECT_EQ(d.at<float>(1, 0), 0.0f);
  EXPECT_EQ(d.at<float>(1, 1), 7.0f);
}

TEST_F(DisparityIoTest, PfmTruncatedRasterNamesTheFile) {
  {
    std::ofstream out(Path("short.pfm"), std::ios::binary);
    out << "Pf\n4 4\n-1.0\n";
    const float one = 1.0f;
    out.write(reinterpret_cast<const char*>(&one), 4);
  }
  try {
    ReadDisparity(Path("short.pfm"));
    FAIL() << "expected DisparityIoError";
  } catch (const DisparityIoError& e) {
    EXPECT_NE(std::string(e.what()).find("short.pfm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST_F(DisparityIoTest, KittiRoundTripKeepsSixteenthsAndMarksNoMatch) {
  const cv::Mat d = Sample();
  WriteDisparity(Path("d.png"), d);  // .png -> KITTI
  const cv::Mat raw = cv::imread(Path("d.png"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 1), 384);  // 1.5 * 256
  EXPECT_EQ(raw.at<std::uint16_t>(0, 0), 0);
  ExpectNear(ReadDisparity(Path("d.png")), d, 0.5 / 256.0);
}

TEST_F(DisparityIoTest, KittiNeverTurnsAValidDisparityIntoNoMatch) {
  cv::Mat d(1, 3, CV_32FC1);
  d.at<float>(0, 0) = 1e-4f;
  d.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(0, 2) = 1e6f;
  WriteDisparity(Path("k.png"), d, DisparityFormat::kKitti16);
  const cv::Mat raw = cv::imread(Path("k.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 0), 1);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 1), 0);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 2), 65535);
}

TEST_F(DisparityIoTest, Plain16UsesTheScale) {
  const cv::Mat d = Sample();
  constexpr double kScale = 0.1;  // disparity = value * 0.1
  WriteDisparity(Path("p.png"), d, DisparityFormat::kPlain16, kScale);
  const cv::Mat raw = cv::imread(Path("p.png"), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 3), 170);  // 17.0 / 0.1
  ExpectNear(ReadDisparity(Path("p.png"), DisparityFormat::kPlain16, kScale), d, 0.05 + 1e-6);
}

TEST_F(DisparityIoTest, Plain8RoundsAndClamps) {
  cv::Mat d(1, 4, CV_32FC1);
  d.at<float>(0, 0) = 2.4f;
  d.at<float>(0, 1) = 2.6f;
  d.at<float>(0, 2) = 300.0f;
  d.at<float>(0, 3) = -1.0f;
  for (const std::string name : {"d.pgm", "d8.png"}) {
    WriteDisparity(Path(name), d, DisparityFormat::kPlain8);
    const cv::Mat back = ReadDisparity(Path(name));  // 8-bit -> plain8
    EXPECT_EQ(back.at<float>(0, 0), 2.0f) << name;
    EXPECT_EQ(back.at<float>(0, 1), 3.0f) << name;
    EXPECT_EQ(back.at<float>(0, 2), 255.0f) << name;
    EXPECT_EQ(back.at<float>(0, 3), 0.0f) << name;
  }
}

TEST_F(DisparityIoTest, AutoPicksPlain8ForPgm) {
  const cv::Mat d = Sample();
  WriteDisparity(Path("a.pgm"), d);
  const cv::Mat raw = cv::imread(Path("a.pgm"), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_8UC1);
  EXPECT_EQ(raw.at<std::uint8_t>(1, 1), 101);  // 100.5 rounds half away from zero
  EXPECT_EQ(raw.at<std::uint8_t>(2, 1), 9);
}

TEST_F(DisparityIoTest, WrongDepthForFormatIsRefused) {
  WriteDisparity(Path("k.png"), Sample(), DisparityFormat::kKitti16);
  EXPECT_THROW(ReadDisparity(Path("k.png"), DisparityFormat::kPlain8), DisparityIoError);
  WriteDisparity(Path("p.pgm"), Sample(), DisparityFormat::kPlain8);
  EXPECT_THROW(ReadDisparity(Path("p.pgm"), DisparityFormat::kKitti16), DisparityIoError);
}

TEST_F(DisparityIoTest, ErrorsNameTheFile) {
  const std::string missing = Path("missing.png");
  try {
    ReadDisparity(missing);
    FAIL() << "expected DisparityIoError";
  } catch (const DisparityIoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(missing, 0), 0u) << e.what();
  }
  try {
    ReadDisparity(Path("missing.pfm"));
    FAIL() << "expected DisparityIoError";
  } catch (const DisparityIoError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.pfm"), std::string::npos) << e.what();
  }
  {
    std::ofstream out(Path("text.pfm"));
    out << "P6\n1 1\n255\n";
  }
  EXPECT_THROW(ReadDisparity(Path("text.pfm")), DisparityIoError);
  EXPECT_THROW(WriteDisparity(Path("d.tiff"), Sample()), DisparityIoError);
  EXPECT_THROW(WriteDisparity(Path("d.pfm"), cv::Mat(2, 2, CV_8UC1)), DisparityIoError);
  EXPECT_THROW(WriteDisparity(Path("no_such_dir/d.pfm"), Sample()), DisparityIoError);
}

// The message of the DisparityIoError reading 'path' throws, or "".
std::string ReadError(const std::string& path, DisparityFormat format = DisparityFormat::kAuto,
                      const ImageSizeLimit& limit = {}) {
  try {
    ReadDisparity(path, format, 1.0 / 256.0, limit);
  } catch (const DisparityIoError& e) {
    return e.what();
  }
  return "";
}

TEST_F(DisparityIoTest, HugeHeadersAreRefusedBeforeAllocating) {
  // 20 bytes that ask for 16 GiB.
  {
    std::ofstream out(Path("huge.pfm"), std::ios::binary);
    out << "Pf\n65536 65536\n-1.0\n";
  }
  EXPECT_TRUE(
      Contains(ReadError(Path("huge.pfm")), {Path("huge.pfm"), "65536x65536", "8192x8192"}));
  // Signature and IHDR of a 16384x16384 16-bit grey PNG.
  {
    std::ofstream out(Path("huge.png"), std::ios::binary);
    out.write(
        "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x40\x00\x00\x00"
        "\x40\x00\x10\x00\x00\x00\x00\xdc\x33\x93\x1b",
        33);
  }
  for (const DisparityFormat format :
       {DisparityFormat::kAuto, DisparityFormat::kKitti16, DisparityFormat::kPlain16}) {
    EXPECT_TRUE(Contains(ReadError(Path("huge.png"), format),
                         {Path("huge.png"), "16384x16384", "8192x8192"}));
  }
}

TEST_F(DisparityIoTest, SizeLimitIsPinnedForEveryFormat) {
  const struct {
    const char* extension;
    DisparityFormat format;
  } kFormats[] = {{".pfm", DisparityFormat::kPfm},
                  {".png", DisparityFormat::kKitti16},
                  {".png", DisparityFormat::kPlain16},
                  {".png", DisparityFormat::kPlain8},
                  {".pgm", DisparityFormat::kPlain8}};
  for (const auto& f : kFormats) {
    const std::string name = std::string("d_") + std::to_string(static_cast<int>(f.format));
    const auto write = [&](int width, int height) {
      const std::string path =
          Path(name + "_" + std::to_string(width) + "x" + std::to_string(height) + f.extension);
      WriteDisparity(path, cv::Mat(height, width, CV_32FC1, cv::Scalar(3.0f)), f.format);
      return path;
    };
    const std::string inside_w = write(8192, 1);
    const std::string inside_h = write(1, 8192);
    EXPECT_EQ(ReadError(inside_w, f.format), "");
    EXPECT_EQ(ReadError(inside_h, f.format), "");
    EXPECT_EQ(ReadDisparity(inside_w, f.format, 1.0 / 256.0).cols, 8192);
    const std::string wide = write(8193, 1);
    EXPECT_TRUE(Contains(ReadError(wide, f.format), {wide, "8193x1", "8192x8192"}));
    const std::string tall = write(1, 8193);
    EXPECT_TRUE(Contains(ReadError(tall, f.format), {tall, "1x8193", "8192x8192"}));
    // A configured limit, just inside and outside on either side.
    const ImageSizeLimit small{100, 50};
    EXPECT_EQ(ReadError(write(100, 50), f.format, small), "");
    EXPECT_TRUE(Contains(ReadError(write(101, 50), f.format, small), {"101x50", "100x50"}));
    EXPECT_TRUE(Contains(ReadError(write(100, 51), f.format, small), {"100x51", "100x50"}));
    EXPECT_EQ(ReadError(write(101, 51), f.format, ImageSizeLimit{101, 51}), "");
  }
}

TEST_F(DisparityIoTest, PfmHeaderIsParsedStrictly) {
  const std::string raster(5 * 3 * 4, '\0');
  const char* const kBad[] = {"Pf\n5 3.5\n-1.0\n", "Pf\n5 3\n-1.0x\n", "Pf\n5 3\nnan\n",
                              "Pf\n5 3\n0\n",      "Pf\n+5 3\n-1.0\n", "Pf\n-5 3\n-1.0\n",
                              "Pf\n5 3 -1.0\t",    "Pfm\n5 3\n-1.0\n", "Pf\n5 3\n1e400\n"};
  int accepted = 0;
  for (const char* header : kBad) {
    {
      std::ofstream out(Path("bad.pfm"), std::ios::binary | std::ios::trunc);
      out << header << raster;
    }
    const std::string error = ReadError(Path("bad.pfm"));
    // "5 3 -1.0\t" is valid: any whitespace separates the fields.
    if (std::string(header) == "Pf\n5 3 -1.0\t") {
      EXPECT_EQ(error, "");
      ++accepted;
      continue;
    }
    EXPECT_EQ(error.rfind(Path("bad.pfm") + ": ", 0), 0u) << "'" << header << "': " << error;
  }
  EXPECT_EQ(accepted, 1);
}

TEST_F(DisparityIoTest, PfmRasterSizeIsCheckedBeforeAllocating) {
  {
    std::ofstream out(Path("short.pfm"), std::ios::binary);
    out << "Pf\n8000 8000\n-1.0\n" << std::string(16, '\0');
  }
  EXPECT_TRUE(Contains(ReadError(Path("short.pfm")),
                       {Path("short.pfm"), "truncated", "8000x8000", "256000000 bytes"}));
}

TEST_F(DisparityIoTest, RefusesFilesThatAreNotDisparityImages) {
  {
    std::ofstream out(Path("text.png"));
    out << "hello";
  }
  EXPECT_TRUE(Contains(ReadError(Path("text.png")), {Path("text.png"), "not a PNG"}));
  ASSERT_TRUE(cv::imwrite(Path("d.jpg"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(9))));
  EXPECT_TRUE(Contains(ReadError(Path("d.jpg")), {Path("d.jpg"), "JPEG", "PNG or PGM"}));
}

TEST(ParseDisparityFormatTest, KnownNamesAndRefusal) {
  EXPECT_EQ(ParseDisparityFormat("auto"), DisparityFormat::kAuto);
  EXPECT_EQ(ParseDisparityFormat("plain8"), DisparityFormat::kPlain8);
  EXPECT_EQ(ParseDisparityFormat("plain16"), DisparityFormat::kPlain16);
  EXPECT_EQ(ParseDisparityFormat("kitti"), DisparityFormat::kKitti16);
  EXPECT_EQ(ParseDisparityFormat("pfm"), DisparityFormat::kPfm);
  EXPECT_THROW(ParseDisparityFormat("PFM"), std::invalid_argument);
  EXPECT_THROW(ParseDisparityFormat(""), std::invalid_argument);
}

// --- Real data beside the project, when present ------------------------------

std::string SharedData() {
  const char* source = std::getenv("XHMAP_SOURCE_DIR");
  return source ? std::string(source) + "/../shared/data" : std::string();
}

TEST(DisparityIoDataTest, ReadsKittiGroundTruth) {
  const std::string path = SharedData() + "/kitti/000010_10_disp_noc.png";
  if (SharedData().empty() || !std::filesystem::exists(path)) {
    GTEST_SKIP() << "shared data absent: " << path;
  }
  const cv::Mat d = ReadDisparity(path);
  ASSERT_EQ(d.type(), CV_32FC1);
  EXPECT_EQ(d.cols, 1226);
  EXPECT_EQ(d.rows, 370);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  int valid = 0;
  double max_d = 0.0;
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      ASSERT_NEAR(d.at<float>(r, c), raw.at<std::uint16_t>(r, c) / 256.0, kPrecision);
      if (d.at<float>(r, c) > 0.0f) ++valid;
      max_d = std::max(max_d, static_cast<double>(d.at<float>(r, c)));
    }
  }
  // Sparse LiDAR ground truth: a good share of the pixels, disparities of a
  // road scene at f = 707 px, B = 0.54 m.
  EXPECT_GT(valid, d.total() / 10);
  EXPECT_LT(valid, d.total());
  EXPECT_GT(max_d, 20.0);
  EXPECT_LT(max_d, 256.0);
}

TEST(DisparityIoDataTest, ReadsSidewalkPgm) {
  const std::string path = SharedData() + "/sidewalk/left_4061_disp.pgm";
  if (SharedData().empty() || !std::filesystem::exists(path)) {
    GTEST_SKIP() << "shared data absent: " << path;
  }
  const cv::Mat d = ReadDisparity(path);
  ASSERT_EQ(d.type(), CV_32FC1);
  EXPECT_EQ(d.cols, 512);
  EXPECT_EQ(d.rows, 384);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_8UC1);
  for (int r = 0; r < d.rows; r += 7) {
    for (int c = 0; c < d.cols; c += 5) {
      ASSERT_EQ(d.at<float>(r, c), static_cast<float>(raw.at<std::uint8_t>(r, c)));
    }
  }
  EXPECT_GT(cv::countNonZero(d), static_cast<int>(d.total() / 2));
}

}  // namespace
}  // namespace xhmap::io
