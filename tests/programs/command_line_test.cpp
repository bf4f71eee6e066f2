// Runs every program of the project with --help, an unknown option and bad
// values: each keeps the conventions of services/common/program/command_line.h.

#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/testing/command_line_checks.h"

namespace {

using xhmap::testing::BadCommandLine;

struct Program {
  std::string name;
  std::string binary;
  std::string required;              // what the program cannot do without
  std::vector<std::string> options;  // --help must name them
  std::vector<BadCommandLine> bad;   // each refused, naming its option
};

// gtest prints the parameter of a failing case.
void PrintTo(const Program& p, std::ostream* out) { *out << p.name; }

const std::vector<std::string> kServiceOptions = {"--config", "--profiles", "--domain"};
const std::vector<BadCommandLine> kServiceBad = {
    {"--domain 999", "--domain"}, {"--domain -1", "--domain"}, {"--config", "--config"}};

std::vector<BadCommandLine> Plus(std::vector<BadCommandLine> a, std::vector<BadCommandLine> b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<Program> Programs() {
  const std::string calibrate = "--focal 486 --baseline 0.12 --output x.yaml a.pfm";
  const std::string scene = "scene.yaml --out scene_out";
  const std::string filter = "--focal 500 --baseline 0.1";
  const std::string peer = "recv-grid --domain 1 --topic t";
  const std::string detect = "--focal 486 --baseline 0.12 --output out a.pfm";
  std::vector<Program> programs = {
      {"camera", XHMAP_CAMERA_BINARY, "", kServiceOptions, kServiceBad},
      {"tilt", XHMAP_TILT_BINARY, "", kServiceOptions, kServiceBad},
      {"obstacles",
       XHMAP_OBSTACLES_BINARY,
       "",
       {"--config", "--profiles", "--domain", "--calibrate"},
       Plus(kServiceBad, {{"--calibrate 0", "--calibrate"}, {"--calibrate x", "--calibrate"}})},
      {"grid_viewer",
       XHMAP_GRID_VIEWER_BINARY,
       "",
       {"--topic", "--domain", "--transport", "--profiles", "--frames", "--timeout", "--plain",
        "--snapshots", "--snapshot-period"},
       {{"--domain 999", "--domain"},
        {"--timeout -1", "--timeout"},
        {"--transport tcp", "--transport"},
        {"--frames x", "--frames"},
        {"--snapshot-period 0", "--snapshot-period"}}},
      {"grid_demo",
       XHMAP_GRID_DEMO_BINARY,
       "",
       {"--domain", "--transport", "--profiles", "--rate", "--frames"},
       {{"--domain 999", "--domain"},
        {"--rate 0", "--rate"},
        {"--rate 101", "--rate"},
        {"--frames -1", "--frames"}}},
      {"calibrate",
       XHMAP_CALIBRATE_BINARY,
       calibrate,
       {"--focal",
        "--baseline",
        "--cx",
        "--cy",
        "--min-disparity",
        "--max-disparity",
        "--level-width",
        "--inlier-threshold",
        "--spread-quantile",
        "--roll",
        "--pitch",
        "--format",
        "--scale16",
        "--max-width",
        "--max-height",
        "--estimate-roll",
        "--plot",
        "--quiet",
        "--output",
        "DISPARITY"},
       {{"--baseline 0.12 --output x.yaml a.pfm", "--focal"},
        {calibrate + " --focal -1", "--focal"},
        {calibrate + " --max-width 0", "--max-width"},
        {calibrate + " --format tiff", "--format"},
        {calibrate + " --roll 1.5", "--roll"},
        {"--focal 486 --baseline 0.12 --output x.yaml", "DISPARITY"}}},
      {"detect",
       XHMAP_DETECT_BINARY,
       detect,
       {"--config", "--pipeline", "--output", "--summary", "--format", "--focal", "--baseline",
        "--cx", "--cy", "--roll", "--pitch", "--rate", "--progress-every", "--disparity-format",
        "--scale16", "--max-width", "--max-height", "INPUT"},
       {{detect + " --format xml", "--format"},
        {detect + " --focal 0", "--focal"},
        {detect + " --rate 0", "--rate"},
        {detect + " --max-height 0", "--max-height"},
        {detect + " --disparity-format tiff", "--disparity-format"},
        {detect + " --pitch 1.5", "--pitch"},
        {"--focal 486 --baseline 0.12 a.pfm", "--output"},
        {"--focal 486 --baseline 0.12 --output out", "INPUT"}}},
      {"match",
       XHMAP_MATCH_BINARY,
       "a_left.png a_right.png",
       {"--config", "--output", "PAIRS"},
       {{"a_left.png", "PAIRS"}, {"--output", "--output"}, {"", "PAIRS"}}},
      {"evaluate",
       XHMAP_EVALUATE_BINARY,
       "a.pfm a_disp.png",
       {"--pipeline", "--evaluation", "--output", "PAIRS"},
       {{"a.pfm", "PAIRS"}, {"a.pfm a_disp.png b.pfm", "PAIRS"}, {"", "PAIRS"}}},
      {"scene",
       XHMAP_SCENE_BINARY,
       scene,
       {"SCENE", "--out", "--frames", "--rate", "--format", "--images"},
       {{scene + " --frames 0", "--frames"},
        {scene + " --rate -1", "--rate"},
        {scene + " --format tiff", "--format"},
        {"scene.yaml", "--out"}}},
      {"ukf_filter",
       XHMAP_UKF_FILTER_BINARY,
       filter,
       {"--focal", "--baseline", "--cx", "--model", "--scheme", "--alpha", "--beta", "--kappa",
        "--q", "--r", "--x0", "--p0"},
       {{filter + " --model cv", "--model"},
        {filter + " --q 1,,2", "--q"},
        {filter + " --focal nan", "--focal"},
        {"--focal 500", "--baseline"}}},
      {"ukf_sim",
       XHMAP_UKF_SIM_BINARY,
       "",
       {"--seed", "--out", "--noise", "--noise-fraction", "--baseline", "--cx", "--q-z", "--q-x",
        "--runs", "--scheme", "--alpha", "--beta", "--kappa"},
       {{"--runs 0", "--runs"},
        {"--seed -1", "--seed"},
        {"--noise-fraction 1", "--noise-fraction"},
        {"--q-z -1", "--q-z"},
        {"--scheme julier --kappa -3", "--scheme"}}},
      {"fastdds_peer",
       XHMAP_FASTDDS_PEER_BINARY,
       peer,
       {"MODE", "--domain", "--topic", "--timeout", "--count", "--corrupt", "--linger",
        "--profiles", "--transport"},
       {{"recv-grid --domain 999 --topic t", "--domain"},
        {peer + " --timeout -1", "--timeout"},
        {peer + " --corrupt header", "--corrupt"},
        {"recv-gird --domain 1 --topic t", "MODE"},
        {"recv-grid --topic t", "--domain"},
        {"recv-grid --domain 1", "--topic"}}},
      {"raw_publisher",
       XHMAP_RAW_PUBLISHER_BINARY,
       "--domain 1",
       {"--domain", "--topic", "--type", "--case", "--count", "--rate", "--width", "--height",
        "--profile", "--wait", "--linger"},
       {{"--domain 999", "--domain"},
        {"--domain 1 --rate 0", "--rate"},
        {"--domain 1 --type png", "--type"},
        {"--domain 1 --case no_such_case", "--case"},
        {"--domain 1 --count -1", "--count"}}},
      {"service_probe",
       XHMAP_SERVICE_PROBE_BINARY,
       "--domain 1",
       {"--domain", "--duration", "--max-grids", "--margin", "--occupied", "--free"},
       {{"--domain 999", "--domain"},
        {"--domain 1 --duration -1", "--duration"},
        {"--domain 1 --occupied 1,2", "--occupied"},
        {"--domain 1 --free 1,x", "--free"},
        {"--duration 5", "--domain"}}},
  };
#ifdef XHMAP_LATENCY_PROBE_BINARY
  programs.push_back({"latency_probe",
                      XHMAP_LATENCY_PROBE_BINARY,
                      "measure --domain 1",
                      {"ROLE", "--domain", "--rate", "--seconds", "--scene"},
                      {{"measure --domain 999", "--domain"},
                       {"publish --domain 1 --rate 0", "--rate"},
                       {"measure --domain 1 --seconds -1", "--seconds"},
                       {"probe --domain 1", "ROLE"}}});
#endif
  return programs;
}

class CommandLineTest : public ::testing::TestWithParam<Program> {};

TEST_P(CommandLineTest, KeepsTheConventions) {
  const Program& p = GetParam();
  xhmap::testing::ExpectCommandLineConventions(p.binary, p.required, p.options, p.bad);
}

INSTANTIATE_TEST_SUITE_P(EveryProgram, CommandLineTest, ::testing::ValuesIn(Programs()),
                         [](const ::testing::TestParamInfo<Program>& info) {
                           return info.param.name;
                         });

}  // namespace
