#include "services/obstacle/ukf/filter_csv.h"
#include "services/obstacle/ukf/filter_csv_command_line.h"

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <CLI/CLI.hpp>

#include "services/common/program/command_line.h"

#include "services/common/testing/error_of.h"

namespace xhmap::ukf {
namespace {

using xhmap::testing::ErrorOf;

// Parses 'args' as xhmap-ukf-filter's command line; 'error' gets what it
// reports, 'status' the exit status or std::nullopt when it goes on.
FilterCsvOptions ParseCommandLine(const std::vector<std::string>& args, std::optional<int>* status,
                                  std::string* error) {
  FilterCsvOptions o;
  CLI::App app(FilterCsvDescription(), "xhmap-ukf-filter");
  AddFilterCsvOptions(app, &o);
  std::ostringstream out, err;
  *status = program::ParseArguments(app, args, out, err);
  *error = err.str();
  return o;
}

FilterCsvOptions Parse(const std::vector<std::string>& args) {
  std::optional<int> status;
  std::string error;
  const FilterCsvOptions o = ParseCommandLine(args, &status, &error);
  EXPECT_EQ(status, std::nullopt) << error;
  return o;
}

std::vector<std::vector<double>> ParseRows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) row.push_back(std::stod(field));
    rows.push_back(row);
  }
  return rows;
}

const char* const kCsv =
    "t,d,u\n"
    "# a comment\n"
    "0.0, 150.0, 18.0\n"
    "\n"
    "0.1,145.0,17.0\r\n"
    "0.25,149.5,17.6\n"
    "0.3,146.0,18.2\n";

// The InputError message of filtering 'csv' with f = 500 px, B = 0.1 m
// and every other option at its default ("" when none is thrown).
std::string RunError(const std::string& csv) {
  const auto o = CompleteFilterCsvOptions(Parse({"--focal", "500", "--baseline", "0.1"}));
  return ErrorOf<InputError>([&] {
    std::istringstream in(csv);
    std::ostringstream out;
    std::ostringstream err;
    RunFilterCsv(o, in, out, err);
  });
}

TEST(FilterCsvTest, ParsesEveryOption) {
  const auto o = Parse(
      {"--focal",  "700",    "--baseline=0.5", "--cx", "-3.5",     "--model", "const-velocity",
       "--scheme", "merwe",  "--alpha",        "0.3",  "--beta",   "1",       "--kappa",
       "-1",       "--q",    "1,2,3,4",        "--r",  "0.5,0.25", "--x0",    "0,5,-1,0",
       "--p0",     "1,1,2,2"});
  EXPECT_EQ(o.camera.focal_px, 700.0);
  EXPECT_EQ(o.camera.baseline_m, 0.5);
  EXPECT_EQ(o.camera.cx_px, -3.5);
  EXPECT_EQ(o.model, FilterModel::kConstantVelocity);
  EXPECT_EQ(o.sigma_points.scheme, SigmaScheme::kMerwe);
  EXPECT_EQ(o.sigma_points.alpha, 0.3);
  EXPECT_EQ(o.sigma_points.beta, 1.0);
  EXPECT_EQ(o.sigma_points.kappa, -1.0);
  EXPECT_EQ(o.q, (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(o.r, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(o.x0, (std::vector<double>{0, 5, -1, 0}));
  EXPECT_EQ(o.p0, (std::vector<double>{1, 1, 2, 2}));
  std::optional<int> status;
  std::string error;
  ParseCommandLine({"--focal", "1", "--help"}, &status, &error);
  EXPECT_EQ(status, 0);
}

TEST(FilterCsvTest, BadArgumentsNameTheOption) {
  // What the program reports, without its name and the hint.
  const auto parse = [](std::vector<std::string> args) {
    std::optional<int> status;
    std::string error;
    ParseCommandLine(args, &status, &error);
    EXPECT_EQ(status, 2) << error;
    const std::string prefix = "xhmap-ukf-filter: ", suffix = " (see --help)\n";
    EXPECT_EQ(error.rfind(prefix, 0), 0u) << error;
    EXPECT_EQ(error.size() - error.rfind(suffix), suffix.size()) << error;
    return error.substr(prefix.size(), error.size() - prefix.size() - suffix.size());
  };
  EXPECT_EQ(parse({"--focal", "500"}), "--baseline is required");
  EXPECT_EQ(parse({"--focal", "abc", "--baseline", "1"}),
            "--focal: expected a finite number, got 'abc'");
  EXPECT_EQ(parse({"--focal", "500", "--baseline", "1", "--fcal", "3"}),
            "The following arguments were not expected: 3 --fcal");
  EXPECT_EQ(parse({"--focal", "500", "--baseline"}), "--baseline: 1 required M missing");
  EXPECT_EQ(parse({"--focal", "500", "--baseline", "1", "--model", "cv"}),
            "--model: cv not in {const-position,const-velocity}");
  EXPECT_EQ(parse({"--focal", "500", "--baseline", "1", "--scheme", "unscented"}),
            "--scheme: unscented not in {julier,merwe,simon}");
  EXPECT_EQ(parse({"--focal", "500", "--baseline", "1", "--q", "1,,2"}),
            "--q: expected comma-separated finite numbers, got '1,,2'");
  EXPECT_EQ(parse({"--focal", "500", "--baseline", "1", "--r", "nan,1"}),
            "--r: expected comma-separated finite numbers, got 'nan,1'");

  const auto complete = [](std::vector<std::string> args) {
    return ErrorOf<UsageError>([&] { CompleteFilterCsvOptions(Parse(args)); });
  };
  EXPECT_EQ(
      complete({"--focal", "500", "--baseline", "1", "--model", "const-velocity", "--q", "1,2"}),
      "--q: expected 4 values for --model const-velocity, got 2");
  EXPECT_EQ(complete({"--focal", "500", "--baseline", "1", "--p0", "1,0"}),
            "--p0: values must be > 0");
  EXPECT_EQ(complete({"--focal", "-5", "--baseline", "1"}), "--focal: must be > 0");
  EXPECT_EQ(complete({"--focal", "5", "--baseline", "1", "--scheme", "julier", "--kappa", "-3"}),
            "--scheme julier: julier needs n + kappa > 0, got n = 2, kappa = -3");
  EXPECT_EQ(complete({"--focal", "5", "--baseline", "1", "--x0", "1.5,-0.2"}), "");
}

TEST(FilterCsvTest, ParsesMeasurementLines) {
  const CsvMeasurement m = ParseMeasurementLine(" 0.5 , 147.7,17.5 ", 1);
  EXPECT_EQ(m.t_s, 0.5);
  EXPECT_EQ(m.d_px, 147.7);
  EXPECT_EQ(m.u_px, 17.5);
  const auto error = [](const std::string& line) {
    return ErrorOf<InputError>([&] { ParseMeasurementLine(line, 7); });
  };
  EXPECT_EQ(error("1,2"), "line 7: expected 3 fields 't,d,u', got 2");
  EXPECT_EQ(error("1,2,3,4"), "line 7: expected 3 fields 't,d,u', got 4");
  EXPECT_EQ(error("1,nan,3"), "line 7: d: expected a finite number, got 'nan'");
  EXPECT_EQ(error("1,2,inf"), "line 7: u: expected a finite number, got 'inf'");
  EXPECT_EQ(error("x,2,3"), "line 7: t: expected a finite number, got 'x'");
  EXPECT_EQ(error("1,0,3"), "line 7: d: disparity must be > 0, got '0'");
  EXPECT_EQ(error("1,-2,3"), "line 7: d: disparity must be > 0, got '-2'");
  EXPECT_EQ(error("1,2,"), "line 7: u: expected a finite number, got ''");
}

TEST(FilterCsvTest, HeaderAndRowFormat) {
  EXPECT_EQ(FilterCsvHeader(FilterModel::kConstantPosition), "t,Z,X,P_Z_Z,P_Z_X,P_X_Z,P_X_X");
  EXPECT_EQ(FilterCsvHeader(FilterModel::kConstantVelocity).substr(0, 30),
            "t,X,Z,vX,vZ,P_X_X,P_X_Z,P_X_vX");
  const double state[] = {1.0, 0.1};
  // Column-major [[1, 2], [3, 4]].
  const double covariance[] = {1.0, 3.0, 2.0, 4.0};
  EXPECT_EQ(FormatRow(1.5, state, 2, covariance), "1.5,1,0.10000000000000001,1,2,3,4");
}

// Filters kCsv through the library directly, the way the tool must.
template <typename Filter, typename Model, typename Measurement>
std::vector<std::vector<double>> Reference(const FilterCsvOptions& o,
                                           const typename Filter::State& x0) {
  const double rows[][3] = {
      {0.0, 150.0, 18.0}, {0.1, 145.0, 17.0}, {0.25, 149.5, 17.6}, {0.3, 146.0, 18.2}};
  constexpr int kN = Model::kStateDim;
  Filter filter(o.sigma_points);
  typename Filter::StateCovariance P0 = Filter::StateCovariance::Zero();
  typename Filter::StateCovariance Q = Filter::StateCovariance::Zero();
  for (int i = 0; i < kN; ++i) {
    P0(i, i) = o.p0[i];
    Q(i, i) = o.q[i];
  }
  EXPECT_EQ(filter.Reset(x0, P0), Status::kOk);
  Measurement h;
  h.camera = o.camera;
  const Eigen::Matrix2d R = Eigen::Vector2d(o.r[0], o.r[1]).asDiagonal();
  std::vector<std::vector<double>> out;
  double previous = rows[0][0];
  for (const auto& row : rows) {
    EXPECT_EQ(filter.Predict(Model{}, row[0] - previous, Q), Status::kOk);
    EXPECT_EQ(filter.Update(h, Eigen::Vector2d(row[1], row[2]), R), Status::kOk);
    previous = row[0];
    std::vector<double> line = {row[0]};
    for (int i = 0; i < kN; ++i) line.push_back(filter.state()[i]);
    for (int r = 0; r < kN; ++r) {
      for (int c = 0; c < kN; ++c) line.push_back(filter.covariance()(r, c));
    }
    out.push_back(line);
  }
  return out;
}

void ExpectSameRows(const std::vector<std::vector<double>>& a,
                    const std::vector<std::vector<double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    // 17 significant digits round-trip exactly.
    for (std::size_t j = 0; j < a[i].size(); ++j) EXPECT_EQ(a[i][j], b[i][j]) << i << ", " << j;
  }
}

TEST(FilterCsvTest, ConstantPositionMatchesLibrary) {
  const auto o = CompleteFilterCsvOptions(
      Parse({"--focal", "1774.6", "--baseline", "0.12", "--cx", "2", "--r", "0.1,0.2"}));
  std::istringstream in(kCsv);
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(RunFilterCsv(o, in, out, err), 0);
  EXPECT_EQ(err.str(), "");
  std::string header;
  const auto rows = ParseRows(out.str(), &header);
  EXPECT_EQ(header, FilterCsvHeader(FilterModel::kConstantPosition));
  // x0 triangulated from the first line: Z = f B / d, X = (u - cx) Z / f.
  const double z0 = 1774.6 * 0.12 / 150.0;
  const Eigen::Vector2d x0(z0, (18.0 - 2.0) * z0 / 1774.6);
  ExpectSameRows(
      rows,
      Reference<ConstantPositionFilter, ConstantPositionModel, ConstantPositionMeasurement>(o, x0));
}

TEST(FilterCsvTest, ConstantVelocityMatchesLibrary) {
  const auto o = CompleteFilterCsvOptions(
      Parse({"--focal", "1774.6", "--baseline", "0.12", "--model", "const-velocity", "--scheme",
             "merwe", "--alpha", "0.5", "--x0", "0.02,1.4,0,0.1", "--q", "1e-4,1e-4,1e-3,1e-3",
             "--p0", "0.01,0.02,0.5,0.5"}));
  std::istringstream in(kCsv);
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(RunFilterCsv(o, in, out, err), 0);
  std::string header;
  const auto rows = ParseRows(out.str(), &header);
  ExpectSameRows(
      rows, Reference<ConstantVelocityFilter, ConstantVelocityModel, ConstantVelocityMeasurement>(
                o, Eigen::Vector4d(0.02, 1.4, 0.0, 0.1)));
}

TEST(FilterCsvTest, BadLinesNameTheirNumber) {
  EXPECT_EQ(RunError("t,d,u\n0,20,300\n1,nan,300\n"),
            "line 3: d: expected a finite number, got 'nan'");
  EXPECT_EQ(RunError("0,20,300\n1,20,300\n0.5,20,300\n"),
            "line 3: t = 0.5 is before the previous t = 1");
  // Only the first line may be a header.
  EXPECT_EQ(RunError("0,20,300\nt,d,u\n"), "line 2: t: expected a finite number, got 't'");
  EXPECT_EQ(RunError("0,0,300\n"), "line 1: d: disparity must be > 0, got '0'");
}

TEST(FilterCsvTest, RefusedStepIsReportedAndStateKept) {
  // Z = 0.05 m with sigma_Z = 1 m: sigma points behind the camera.
  const auto o = CompleteFilterCsvOptions(
      Parse({"--focal", "500", "--baseline", "0.1", "--x0", "0.05,0", "--p0", "1,1"}));
  std::istringstream in("0,20,300\n");
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(RunFilterCsv(o, in, out, err), 1);
  EXPECT_EQ(err.str(),
            "line 1: update refused: sigma point outside the measurement model's domain\n");
  std::string header;
  const auto rows = ParseRows(out.str(), &header);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0][1], 0.05, 1e-15);
  EXPECT_NEAR(rows[0][2], 0.0, 1e-15);
}

TEST(FilterCsvTest, TimeIsBounded) {
  const auto error = [](const std::string& line) {
    return ErrorOf<InputError>([&] { ParseMeasurementLine(line, 4); });
  };
  EXPECT_EQ(error("1e10,2,3"), "");
  EXPECT_EQ(error("-1e10,2,3"), "");
  EXPECT_EQ(error("10000000000.001,2,3"),
            "line 4: t: 10000000000.001 s is outside [-1e+10, 1e+10] s");
  EXPECT_EQ(error("-1e308,2,3"), "line 4: t: -1e308 s is outside [-1e+10, 1e+10] s");
  // Line numbers past the range of int are named as they are.
  EXPECT_EQ(ErrorOf<InputError>([] { ParseMeasurementLine("x,2,3", 3000000000LL); }),
            "line 3000000000: t: expected a finite number, got 'x'");
}

TEST(FilterCsvTest, RunRefusesAbsurdInput) {
  // A dt of 2e308 s does not exist: the second time is refused.
  EXPECT_EQ(RunError("-1e10,20,300\n1e308,20,300\n"),
            "line 2: t: 1e308 s is outside [-1e+10, 1e+10] s");
  // The longest line allowed, then one character more.
  const std::string row = "0,20,300";
  const std::string longest = std::string(kMaxCsvLineChars - row.size(), ' ') + row;
  EXPECT_EQ(RunError(longest + "\n"), "");
  EXPECT_EQ(RunError(longest), "");  // no newline at the end
  EXPECT_EQ(RunError("0,20,300\n " + longest + "\n"),
            "line 2: longer than 4096 characters (not a 't,d,u' line)");
  EXPECT_EQ(RunError("0,20,300\n " + longest),  // one more, and no newline at the end
            "line 2: longer than 4096 characters (not a 't,d,u' line)");
  EXPECT_EQ(RunError("0,20,300\n" + longest + "\r\n"), "");  // the '\r' of "\r\n" is not counted
  EXPECT_EQ(RunError("0,20,300\n" + longest + "\r"), "");
  EXPECT_EQ(RunError("0,20,300\n " + longest + "\r\n"),
            "line 2: longer than 4096 characters (not a 't,d,u' line)");
  // Stops at the limit instead of reading a huge line into memory.
  EXPECT_EQ(RunError(std::string(1 << 22, '1')),
            "line 1: longer than 4096 characters (not a 't,d,u' line)");
  // A first measurement that triangulates to no finite position.
  const auto far = CompleteFilterCsvOptions(Parse({"--focal", "1e6", "--baseline", "1e3"}));
  EXPECT_EQ(ErrorOf<InputError>([&] {
              std::istringstream in("0,1e-300,300\n");
              std::ostringstream out;
              std::ostringstream err;
              RunFilterCsv(far, in, out, err);
            }),
            "line 1: cannot triangulate the first measurement (d = 1e-300 px gives no finite "
            "position)");
}

TEST(FilterCsvTest, CameraProductMustBeFinite) {
  const auto complete = [](std::vector<std::string> args) {
    return ErrorOf<UsageError>([&] { CompleteFilterCsvOptions(Parse(args)); });
  };
  EXPECT_EQ(complete({"--focal", "1e200", "--baseline", "1e200"}),
            "--focal, --baseline: focal * baseline is not finite (1e+200 px * 1e+200 m)");
  EXPECT_EQ(complete({"--focal", "1e200", "--baseline", "1e100"}), "");
}

// The built program gives the library's output and the documented exit codes.
class FilterProgramTest : public ::testing::Test {
 protected:
  static std::string Binary() { return XHMAP_UKF_FILTER_BINARY; }

  // Runs the program with 'args' on 'input'; returns its exit status.
  int RunProgram(const std::string& args, const std::string& input, std::string* output) {
    // Unique per process and call: ctest runs test cases in parallel.
    static int calls = 0;
    const std::string stem = ::testing::TempDir() + "/xhmap_ukf_filter_" +
                             std::to_string(::getpid()) + "_" + std::to_string(++calls);
    const std::string in_path = stem + "_in.csv";
    const std::string out_path = stem + "_out.csv";
    std::ofstream(in_path) << input;
    const std::string command =
        Binary() + " " + args + " < " + in_path + " > " + out_path + " 2> /dev/null";
    const int status = std::system(command.c_str());
    std::ifstream out(out_path);
    std::ostringstream text;
    text << out.rdbuf();
    *output = text.str();
    std::remove(in_path.c_str());
    std::remove(out_path.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

TEST_F(FilterProgramTest, OutputEqualsLibrary) {
  const std::vector<std::string> args = {"--focal", "1774.6",  "--baseline", "0.12", "--scheme",
                                         "julier",  "--kappa", "1",          "--q",  "1e-6,2e-6"};
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  std::string program_output;
  ASSERT_EQ(RunProgram(joined, kCsv, &program_output), 0);
  std::istringstream in(kCsv);
  std::ostringstream out;
  std::ostringstream err;
  RunFilterCsv(Parse(args), in, out, err);
  EXPECT_EQ(program_output, out.str());
  EXPECT_EQ(program_output.substr(0, program_output.find('\n')),
            FilterCsvHeader(FilterModel::kConstantPosition));
}

TEST_F(FilterProgramTest, ExitCodes) {
  std::string output;
  EXPECT_EQ(RunProgram("--focal 500 --baseline 0.1", "0,20,300\n1,x,2\n", &output), 2);
  EXPECT_EQ(RunProgram("--focal 500", "0,20,300\n", &output), 2);
  EXPECT_EQ(RunProgram("--focal 500 --baseline 0.1 --bogus 1", "0,20,300\n", &output), 2);
  EXPECT_EQ(RunProgram("--focal 500 --baseline 0.1 --x0 0.05,0 --p0 1,1", "0,20,300\n", &output),
            1);
  EXPECT_EQ(RunProgram("--help", "", &output), 0);
  EXPECT_NE(output.find("Usage: xhmap-ukf-filter"), std::string::npos);
}

}  // namespace
}  // namespace xhmap::ukf
