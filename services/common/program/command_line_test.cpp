#include "services/common/program/command_line.h"

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/testing/text_assertions.h"

namespace xhmap::program {
namespace {

using xhmap::testing::Contains;

// A program with the shared options and one list.
class CommandLineTest : public ::testing::Test {
 protected:
  CommandLineTest() : app_("Does nothing.", "xhmap-test") {
    AddDomainOption(app_, &domain_, "ROS_DOMAIN_ID");
    AddProfilesOption(app_, &profiles_);
    AddTransportOption(app_, &transport_);
    app_.add_option("--scale", scale_, "a factor")->check(Finite());
    app_.add_option("--point", point_, "x,y,z [m]")->check(FiniteList(3));
    app_.add_option("--timeout", timeout_s_, "[s]")->check(Positive());
    app_.add_option("--linger", linger_s_, "[s]")->check(NonNegative());
  }

  // The status Parse() gives, std::nullopt shown as -1.
  int Parse(std::vector<std::string> args) {
    out_.str("");
    err_.str("");
    return ParseArguments(app_, std::move(args), out_, err_).value_or(-1);
  }

  CLI::App app_;
  int domain_ = -1;
  std::string profiles_;
  std::string transport_ = "localhost";
  double scale_ = 1.0;
  std::string point_;
  double timeout_s_ = 1.0;
  double linger_s_ = 1.0;
  std::ostringstream out_;
  std::ostringstream err_;
};

TEST_F(CommandLineTest, ParsesTheSharedOptions) {
  EXPECT_EQ(Parse({"--domain", "232", "--profiles", "p.xml", "--transport=udp"}), -1);
  EXPECT_EQ(domain_, 232);
  EXPECT_EQ(profiles_, "p.xml");
  EXPECT_EQ(transport_, "udp");
  EXPECT_EQ(err_.str(), "");
}

TEST_F(CommandLineTest, AbsentOptionsKeepTheirValues) {
  EXPECT_EQ(Parse({}), -1);
  EXPECT_EQ(domain_, -1);
  EXPECT_EQ(transport_, "localhost");
}

TEST_F(CommandLineTest, HelpIsStatus0AndNamesEveryOption) {
  EXPECT_EQ(Parse({"--help"}), 0);
  EXPECT_TRUE(Contains(out_.str(), {"Does nothing.", "Usage: xhmap-test", "--domain", "0 to 232",
                                    "--profiles", "--transport", "discovery_client", "--scale"}));
  EXPECT_EQ(err_.str(), "");
}

TEST_F(CommandLineTest, ABadCommandLineIsStatus2WithOneLineNamingTheOption) {
  EXPECT_EQ(Parse({"--domian", "3"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"xhmap-test: ", "--domian", "(see --help)\n"})) << err_.str();
  EXPECT_EQ(err_.str().find('\n'), err_.str().size() - 1) << err_.str();
  EXPECT_EQ(out_.str(), "");
  EXPECT_EQ(Parse({"--domain", "233"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--domain", "233"})) << err_.str();
  EXPECT_EQ(Parse({"--domain", "-1"}), kExitUsage);
  EXPECT_EQ(Parse({"--domain", "4x"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--domain", "4x"})) << err_.str();
  EXPECT_EQ(Parse({"--domain"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--domain"})) << err_.str();
  EXPECT_EQ(Parse({"--transport", "tcp"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--transport", "tcp"})) << err_.str();
  EXPECT_EQ(err_.str().find('\n'), err_.str().size() - 1) << err_.str();
}

TEST_F(CommandLineTest, FiniteRefusesWhatCli11WouldConvert) {
  EXPECT_EQ(Parse({"--scale", "-2.5e-3"}), -1);
  EXPECT_EQ(scale_, -2.5e-3);
  for (const char* bad : {"nan", "inf", "1e999", "1.5x", ""}) {
    EXPECT_EQ(Parse({"--scale", bad}), kExitUsage) << bad;
    EXPECT_TRUE(Contains(err_.str(), {"--scale", "expected a finite number"})) << err_.str();
  }
}

TEST_F(CommandLineTest, PositiveAndNonNegativeAreFinite) {
  EXPECT_EQ(Parse({"--timeout", "0.5", "--linger", "0"}), -1);
  EXPECT_EQ(timeout_s_, 0.5);
  EXPECT_EQ(linger_s_, 0.0);
  for (const char* bad : {"0", "-1", "inf", "nan"}) {
    EXPECT_EQ(Parse({"--timeout", bad}), kExitUsage) << bad;
    EXPECT_TRUE(Contains(err_.str(), {"--timeout: expected a finite number > 0, got '"}))
        << err_.str();
  }
  EXPECT_EQ(Parse({"--linger", "-0.1"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--linger: expected a finite number >= 0, got '-0.1'"}))
      << err_.str();
}

TEST_F(CommandLineTest, ARepeatedOptionTakesItsLastValue) {
  EXPECT_EQ(Parse({"--domain", "3", "--domain=4"}), -1);
  EXPECT_EQ(domain_, 4);
}

TEST_F(CommandLineTest, FiniteListChecksEveryNumberAndTheCount) {
  EXPECT_EQ(Parse({"--point", "-1.5,0,2e-1"}), -1);
  EXPECT_EQ(SplitFiniteList(point_), (std::vector<double>{-1.5, 0.0, 0.2}));
  EXPECT_EQ(Parse({"--point", "1,,2"}), kExitUsage);
  EXPECT_TRUE(
      Contains(err_.str(), {"--point: expected comma-separated finite numbers, got '1,,2'"}))
      << err_.str();
  EXPECT_EQ(Parse({"--point", "1,2"}), kExitUsage);
  EXPECT_TRUE(Contains(err_.str(), {"--point: expected 3 comma-separated numbers"})) << err_.str();
  EXPECT_EQ(Parse({"--point", "1,nan,2"}), kExitUsage);
}

TEST_F(CommandLineTest, ARefusalAfterParsingReadsTheSame) {
  EXPECT_EQ(RefuseCommandLine(app_, "--scale: must fit --point", err_), kExitUsage);
  EXPECT_EQ(err_.str(), "xhmap-test: --scale: must fit --point (see --help)\n");
}

TEST(CommandLineRequiredTest, ARequiredDomainIsNamedWhenMissing) {
  CLI::App app("Needs a domain.", "xhmap-test");
  int domain = -1;
  AddDomainOption(app, &domain, "");
  std::ostringstream out, err;
  EXPECT_EQ(ParseArguments(app, {}, out, err), kExitUsage);
  EXPECT_TRUE(Contains(err.str(), {"--domain", "required"})) << err.str();
  EXPECT_EQ(ParseArguments(app, {"--domain", "0"}, out, err), std::nullopt);
  EXPECT_EQ(domain, 0);
}

}  // namespace
}  // namespace xhmap::program
