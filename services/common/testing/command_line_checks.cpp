#include "services/common/testing/command_line_checks.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "services/common/testing/run_program.h"

namespace xhmap::testing {
namespace {

// A refusal: status 2, nothing on standard output, one line on standard
// error that names 'option' and points to --help.
void ExpectRefused(const std::string& binary, const std::string& args, const std::string& option) {
  const ProgramRun run = RunProgram(binary, args);
  EXPECT_EQ(run.status, 2) << args << "\n" << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << "\n" << run.err;
  EXPECT_NE(run.err.find(option), std::string::npos) << args << "\n" << run.err;
  EXPECT_NE(run.err.find("--help"), std::string::npos) << args << "\n" << run.err;
}

}  // namespace

void ExpectCommandLineConventions(const std::string& binary, const std::string& required,
                                  const std::vector<std::string>& options,
                                  const std::vector<BadCommandLine>& bad) {
  const ProgramRun help = RunProgram(binary, "--help");
  EXPECT_EQ(help.status, 0) << help.err;
  EXPECT_NE(help.out.find("Usage: "), std::string::npos) << help.out;
  for (const std::string& option : options) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option << " not in\n" << help.out;
  }
  ExpectRefused(binary, required + " --no-such-option", "--no-such-option");
  for (const BadCommandLine& b : bad) ExpectRefused(binary, b.args, b.option);
}

}  // namespace xhmap::testing
