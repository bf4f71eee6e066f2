#include "services/obstacle/detect_command_line.h"

#include <sstream>

#include <gtest/gtest.h>

#include "services/common/testing/temp_dir.h"

namespace xhmap::obstacle {
namespace {

class DetectCommandLineTest : public ::testing::Test {
 protected:
  DetectCommandLineTest() : dir_("detect_cli"), frame_(dir_.Write("f.pfm", "x")) {}

  // The status, or -1 when the program would go on.
  int Parse(std::vector<std::string> args) {
    arguments_ = DetectArguments();
    out_.str("");
    err_.str("");
    const auto status = ParseDetectCommandLine(args, &arguments_, out_, err_);
    return status ? *status : -1;
  }
  // The arguments every file run needs, then 'more', then the frame.
  int ParseFileRun(std::vector<std::string> more) {
    std::vector<std::string> args = {"--output", dir_.File("out"), "--focal",
                                     "486",      "--baseline",     "0.12"};
    args.insert(args.end(), more.begin(), more.end());
    args.push_back(frame_);
    return Parse(args);
  }
  bool ErrorHas(const std::string& part) const {
    return err_.str().find(part) != std::string::npos;
  }

  testing::TempDir dir_;
  std::string frame_;
  DetectArguments arguments_;
  std::ostringstream out_;
  std::ostringstream err_;
};

TEST_F(DetectCommandLineTest, FileRunDefaults) {
  ASSERT_EQ(ParseFileRun({}), -1) << err_.str();
  EXPECT_EQ(arguments_.config_path, "config/obstacle.yaml");
  EXPECT_EQ(arguments_.format, RowFormat::kCsv);
  EXPECT_FALSE(arguments_.summary);
  EXPECT_FALSE(arguments_.fixed_tilt.has_value());
  EXPECT_DOUBLE_EQ(arguments_.focal_px, 486.0);
  EXPECT_EQ(arguments_.inputs, std::vector<std::string>{frame_});
  ASSERT_EQ(ParseFileRun({"--format", "json", "--summary", "--pitch", "0.1"}), -1) << err_.str();
  EXPECT_EQ(arguments_.format, RowFormat::kJson);
  EXPECT_TRUE(arguments_.summary);
  ASSERT_TRUE(arguments_.fixed_tilt.has_value());
  EXPECT_DOUBLE_EQ(arguments_.fixed_tilt->pitch_rad, 0.1);
  EXPECT_DOUBLE_EQ(arguments_.fixed_tilt->roll_rad, 0.0);
}

TEST_F(DetectCommandLineTest, HelpExitsZero) {
  EXPECT_EQ(Parse({"--help"}), 0);
  EXPECT_NE(out_.str().find("--summary"), std::string::npos);
}

TEST_F(DetectCommandLineTest, OutputMustBeGivenAndNotEmpty) {
  EXPECT_EQ(Parse({"--focal", "486", "--baseline", "0.12", frame_}), 2);
  EXPECT_TRUE(ErrorHas("--output")) << err_.str();
  EXPECT_EQ(Parse({"--output", "", "--focal", "486", "--baseline", "0.12", frame_}), 2);
  EXPECT_TRUE(ErrorHas("--output")) << err_.str();
}

TEST_F(DetectCommandLineTest, FilesNeedTheCamera) {
  EXPECT_EQ(Parse({"--output", "o", "--baseline", "0.12", frame_}), 2);
  EXPECT_TRUE(ErrorHas("--focal")) << err_.str();
  EXPECT_EQ(Parse({"--output", "o", "--focal", "486", frame_}), 2);
  EXPECT_TRUE(ErrorHas("--baseline")) << err_.str();
  // A recording carries f and B.
  EXPECT_EQ(Parse({"--output", "o", dir_.Write("run.mcap", "x")}), -1) << err_.str();
}

TEST_F(DetectCommandLineTest, TiltBelowOneRadian) {
  EXPECT_EQ(ParseFileRun({"--roll", "0.999"}), -1) << err_.str();
  EXPECT_EQ(ParseFileRun({"--roll", "1.0"}), 2);
  EXPECT_TRUE(ErrorHas("--roll")) << err_.str();
  EXPECT_EQ(ParseFileRun({"--pitch", "-0.999"}), -1) << err_.str();
  EXPECT_EQ(ParseFileRun({"--pitch", "-1.0"}), 2);
  EXPECT_EQ(ParseFileRun({"--pitch", "nan"}), 2);
}

TEST_F(DetectCommandLineTest, RateAndProgressBounds) {
  EXPECT_EQ(ParseFileRun({"--rate", "0.001"}), -1) << err_.str();
  EXPECT_EQ(ParseFileRun({"--rate", "0"}), 2);
  EXPECT_TRUE(ErrorHas("--rate")) << err_.str();
  EXPECT_EQ(ParseFileRun({"--progress-every", "1"}), -1) << err_.str();
  EXPECT_EQ(ParseFileRun({"--progress-every", "0"}), 2);
  EXPECT_TRUE(ErrorHas("--progress-every")) << err_.str();
  EXPECT_EQ(ParseFileRun({"--format", "xml"}), 2);
  EXPECT_TRUE(ErrorHas("--format")) << err_.str();
}

TEST_F(DetectCommandLineTest, BadInputsAreNamed) {
  const std::string missing = dir_.File("missing.pfm");
  EXPECT_EQ(Parse({"--output", "o", "--focal", "486", "--baseline", "0.12", missing}), 2);
  EXPECT_TRUE(ErrorHas(missing)) << err_.str();
  const std::string jpeg = dir_.Write("frame.jpg", "x");
  EXPECT_EQ(Parse({"--output", "o", "--focal", "486", "--baseline", "0.12", jpeg}), 2);
  EXPECT_TRUE(ErrorHas(jpeg) && ErrorHas("unknown input type")) << err_.str();
  EXPECT_EQ(Parse({"--output", "o", "--focal", "486", "--baseline", "0.12"}), 2);  // no input
}

}  // namespace
}  // namespace xhmap::obstacle
