#include "services/common/disparity_io/image_header.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "services/common/testing/error_of.h"
#include "services/common/testing/temp_dir.h"
#include "services/common/testing/text_assertions.h"

namespace xhmap::io {
namespace {

using xhmap::testing::Contains;

// The first 33 bytes of a PNG: signature and an IHDR (with its checksum) of
// a 16384x16384 16-bit grey image. Followed by real image data this is the
// half-megabyte file that decodes to 512 MiB.
const char kHuge16BitPngHeader[] =
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x40\x00\x00\x00\x40"
    "\x00\x10\x00\x00\x00\x00\xdc\x33\x93\x1b";

class ImageHeaderTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return dir_.File(name); }

  std::string WriteBytes(const std::string& name, const std::string& bytes) const {
    std::ofstream(Path(name), std::ios::binary) << bytes;
    return Path(name);
  }

  std::string WriteImage(const std::string& name, const cv::Mat& image) const {
    EXPECT_TRUE(cv::imwrite(Path(name), image)) << name;
    return Path(name);
  }

  xhmap::testing::TempDir dir_{"image_header"};
};

using xhmap::testing::ErrorOf;

void ExpectImage(const ImageHeader& h, ImageFileFormat format, int width_px, int height_px,
                 int channels) {
  EXPECT_EQ(h.format, format);
  EXPECT_EQ(h.width_px, width_px);
  EXPECT_EQ(h.height_px, height_px);
  EXPECT_EQ(h.channels, channels);
}

TEST_F(ImageHeaderTest, ReadsPngHeaders) {
  ImageHeader h = ReadImageHeader(WriteImage("g8.png", cv::Mat(3, 5, CV_8UC1, cv::Scalar(7))));
  ExpectImage(h, ImageFileFormat::kPng, 5, 3, 1);
  EXPECT_EQ(h.bit_depth, 8);
  EXPECT_EQ(h.raster_bytes, 0u);
  h = ReadImageHeader(WriteImage("g16.png", cv::Mat(2, 9, CV_16UC1, cv::Scalar(700))));
  EXPECT_EQ(h.width_px, 9);
  EXPECT_EQ(h.bit_depth, 16);
  h = ReadImageHeader(WriteImage("c.png", cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3))));
  EXPECT_EQ(h.channels, 3);
  EXPECT_EQ(h.height_px, 4);
}

TEST_F(ImageHeaderTest, ReadsPnmHeadersWithComments) {
  ImageHeader h = ReadImageHeader(
      WriteBytes("a.pgm", "P5\n# made by hand\n5 3 # size\n255\n" + std::string(15, '\x01')));
  ExpectImage(h, ImageFileFormat::kPnm, 5, 3, 1);
  EXPECT_EQ(h.bit_depth, 8);
  EXPECT_EQ(h.raster_offset, 33u);
  EXPECT_EQ(h.raster_bytes, 15u);
  h = ReadImageHeader(WriteBytes("b.pgm", "P5 4 2 65535\n" + std::string(16, '\0')));
  EXPECT_EQ(h.bit_depth, 16);
  EXPECT_EQ(h.raster_bytes, 16u);
  h = ReadImageHeader(WriteImage("c.ppm", cv::Mat(3, 2, CV_8UC3, cv::Scalar(9, 8, 7))));
  EXPECT_EQ(h.channels, 3);
  EXPECT_EQ(h.raster_bytes, 18u);
  h = ReadImageHeader(WriteBytes("d.pgm", "P2\n3 2\n9\n1 2 3\n4 5 6\n"));
  EXPECT_EQ(h.width_px, 3);
  EXPECT_EQ(h.raster_bytes, 0u);  // ASCII: no fixed size
}

TEST_F(ImageHeaderTest, ReadsPfmHeader) {
  const ImageHeader h =
      ReadImageHeader(WriteBytes("d.pfm", "Pf\n5 3\n-1.0\n" + std::string(60, '\0')));
  ExpectImage(h, ImageFileFormat::kPfm, 5, 3, 1);
  EXPECT_EQ(h.pfm_scale, -1.0);
  EXPECT_EQ(h.raster_offset, 12u);
  EXPECT_EQ(h.raster_bytes, 60u);
  EXPECT_EQ(ReadImageHeader(WriteBytes("c.pfm", "PF\n2 2\n1\n")).channels, 3);
}

TEST_F(ImageHeaderTest, PfmHeaderIsStrict) {
  const char* const kBad[] = {
      "Pf\n-5 3\n-1.0\n",    "Pf\n+5 3\n-1.0\n",
      "Pf\n5 3.5\n-1.0\n",   "Pf\n5 0\n-1.0\n",
      "Pf\n5 3\n-1.0x\n",    "Pf\n5 3\nnan\n",
      "Pf\n5 3\ninf\n",      "Pf\n5 3\n0\n",
      "Pf\n5 3\n1e999\n",    "Pf\n5 3\n",
      "Pf\n5 3\n-1.0",       "Pfx\n5 3\n-1.0\n",
      "Pf\n5 three\n-1.0\n", "Pf\n",
  };
  for (const char* bad : kBad) {
    const std::string path = WriteBytes("bad.pfm", std::string(bad) + std::string(64, '\0'));
    const std::string error = ErrorOf<ImageHeaderError>([&] { ReadImageHeader(path); });
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << "'" << bad << "': " << error;
  }
}

TEST_F(ImageHeaderTest, PnmAndPfmSizesArePositiveAndWithinTheFormatsLimit) {
  const auto error = [&](const std::string& name, const std::string& bytes) {
    return ErrorOf<ImageHeaderError>([&] { ReadImageHeader(WriteBytes(name, bytes)); });
  };
  const std::string pgm = Path("s.pgm"), pfm = Path("s.pfm");
  EXPECT_EQ(error("s.pgm", "P5\n0 3\n255\n"),
            pgm + ": garbled PNM header: size '0' x '3', expected two positive integers");
  EXPECT_EQ(error("s.pfm", "Pf\n5 0\n-1.0\n"),
            pfm + ": garbled PFM header: size '5' x '0', expected two positive integers");
  // 2^31 - 1 is the largest side a header may declare; the size cap of the
  // readers comes after that.
  EXPECT_EQ(ReadImageHeader(WriteBytes("m.pgm", "P5\n2147483647 1\n255\n")).width_px, 2147483647);
  EXPECT_EQ(error("s.pgm", "P5\n2147483648 1\n255\n"),
            pgm + ": PNM header declares 2147483648x1, out of range");
  EXPECT_EQ(ReadImageHeader(WriteBytes("m.pfm", "Pf\n1 2147483647\n-1.0\n")).height_px, 2147483647);
  EXPECT_EQ(error("s.pfm", "Pf\n1 2147483648\n-1.0\n"),
            pfm + ": PFM header declares 1x2147483648, out of range");
}

TEST_F(ImageHeaderTest, ReadsJpegAndBmpHeaders) {
  ImageHeader h = ReadImageHeader(WriteImage("a.jpg", cv::Mat(7, 11, CV_8UC1, cv::Scalar(50))));
  ExpectImage(h, ImageFileFormat::kJpeg, 11, 7, 1);
  h = ReadImageHeader(WriteImage("c.jpg", cv::Mat(7, 11, CV_8UC3, cv::Scalar(50, 60, 70))));
  EXPECT_EQ(h.channels, 3);
  h = ReadImageHeader(WriteImage("a.bmp", cv::Mat(5, 13, CV_8UC3, cv::Scalar(1, 2, 3))));
  ExpectImage(h, ImageFileFormat::kBmp, 13, 5, 3);
}

TEST_F(ImageHeaderTest, RefusesWhatItCannotCheck) {
  EXPECT_TRUE(Contains(
      ErrorOf<ImageHeaderError>([&] { ReadImageHeader(WriteBytes("a.tiff", "II*\0abcdefgh")); }),
      {Path("a.tiff"), "not a PNG", "cannot be checked before decoding"}));
  EXPECT_TRUE(
      Contains(ErrorOf<ImageHeaderError>([&] { ReadImageHeader(WriteBytes("t.png", "hello")); }),
               {Path("t.png"), "not a PNG"}));
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadImageHeader(WriteBytes("e.png", "")); }),
                       {"is empty"}));
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadImageHeader(Path("missing.png")); }),
                       {Path("missing.png"), "cannot be opened"}));
}

TEST_F(ImageHeaderTest, RefusesGarbledPngHeaders) {
  const std::string good(kHuge16BitPngHeader, 33);
  EXPECT_EQ(ReadImageHeader(WriteBytes("ok.png", good)).width_px, 16384);
  const auto error = [&](std::string bytes) {
    const std::string path = WriteBytes("bad.png", bytes);
    return ErrorOf<ImageHeaderError>([&] { ReadImageHeader(path); });
  };
  std::string bad_crc = good;
  bad_crc[32] = static_cast<char>(bad_crc[32] ^ 1);
  EXPECT_TRUE(Contains(error(bad_crc), {"garbled PNG header", "checksum"}));
  EXPECT_TRUE(Contains(error(good.substr(0, 20)), {"garbled PNG header", "20 bytes"}));
  std::string not_ihdr = good;
  not_ihdr[12] = 'X';
  EXPECT_TRUE(Contains(error(not_ihdr), {"garbled PNG header", "IHDR"}));
  EXPECT_TRUE(Contains(error(good.substr(0, 8)), {"garbled PNG header"}));
}

TEST_F(ImageHeaderTest, SizeLimitIsPinned) {
  const ImageSizeLimit limit;
  EXPECT_EQ(limit.max_width_px, 8192);
  EXPECT_EQ(limit.max_height_px, 8192);
  EXPECT_EQ(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 8192, 8192, limit); }), "");
  EXPECT_EQ(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 8193, 8192, limit); }),
            "f.png: image of 8193x8192 px exceeds the limit of 8192x8192 px "
            "(max_image_width x max_image_height)");
  EXPECT_NE(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 8192, 8193, limit); }), "");
  EXPECT_NE(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 0, 1, limit); }), "");
  const ImageSizeLimit small{100, 50};
  EXPECT_EQ(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 100, 50, small); }), "");
  EXPECT_NE(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 101, 50, small); }), "");
  EXPECT_NE(ErrorOf<ImageHeaderError>([&] { CheckImageSize("f.png", 100, 51, small); }), "");
}

TEST_F(ImageHeaderTest, HugeHeadersAreRefusedBeforeDecoding) {
  const std::string png = WriteBytes("huge.png", std::string(kHuge16BitPngHeader, 33));
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(png, {}); }),
                       {png, "16384x16384", "8192x8192"}));
  const std::string pfm = WriteBytes("huge.pfm", "Pf\n65536 65536\n-1.0\n");
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(pfm, {}); }),
                       {pfm, "65536x65536", "8192x8192"}));
  // Sides past what an int holds are refused too, not wrapped.
  const std::string pgm = WriteBytes("huge.pgm", "P5 99999999999 1 255\n");
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(pgm, {}); }),
                       {pgm, "99999999999"}));
}

TEST_F(ImageHeaderTest, UncompressedRasterMustBeInTheFile) {
  const std::string header = "Pf\n4 4\n-1.0\n";
  const std::string full = WriteBytes("full.pfm", header + std::string(64, '\0'));
  EXPECT_EQ(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(full, {}); }), "");
  const std::string short_by_one = WriteBytes("short.pfm", header + std::string(63, '\0'));
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(short_by_one, {}); }),
                       {short_by_one, "truncated PFM", "4x4", "64 bytes of raster", "75 bytes"}));
  const std::string pgm = WriteBytes("short.pgm", "P5\n3 3\n255\n" + std::string(8, '\0'));
  EXPECT_TRUE(Contains(ErrorOf<ImageHeaderError>([&] { ReadCheckedImageHeader(pgm, {}); }),
                       {"truncated PNM"}));
}

TEST(DecodedSizeMatchesTest, EqualOrTransposed) {
  ImageHeader h;
  h.width_px = 640;
  h.height_px = 480;
  EXPECT_TRUE(DecodedSizeMatches(h, 640, 480));
  EXPECT_TRUE(DecodedSizeMatches(h, 480, 640));
  EXPECT_FALSE(DecodedSizeMatches(h, 640, 481));
}

}  // namespace
}  // namespace xhmap::io
