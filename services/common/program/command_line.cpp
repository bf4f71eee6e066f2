#include "services/common/program/command_line.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <system_error>
#include <utility>

#include "services/common/text/fields.h"

namespace xhmap::program {
namespace {

// CLI11's messages are single lines but for a few that list choices.
std::string OneLine(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

template <typename Parse>
std::optional<int> Run(CLI::App& app, std::ostream& out, std::ostream& err, Parse parse) {
  for (CLI::Option* option : app.get_options(std::function<bool(CLI::Option*)>{})) {
    if (option->get_expected_max() == 1 &&
        option->get_multi_option_policy() == CLI::MultiOptionPolicy::Throw) {
      option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    }
  }
  try {
    parse();
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    return RefuseCommandLine(app, e.what(), err);
  }
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& TransportProfiles() {
  static const std::vector<std::string> kProfiles = {"default", "localhost", "udp",
                                                     "discovery_client"};
  return kProfiles;
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  return ParseCommandLine(app, argc, argv, std::cout, std::cerr);
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                    std::ostream& out, std::ostream& err) {
  return Run(app, out, err, [&] { app.parse(argc, argv); });
}

std::optional<int> ParseArguments(CLI::App& app, std::vector<std::string> args, std::ostream& out,
                                  std::ostream& err) {
  // CLI11 takes a vector last argument first.
  std::reverse(args.begin(), args.end());
  return Run(app, out, err, [&] { app.parse(std::move(args)); });
}

int RefuseCommandLine(const CLI::App& app, const std::string& what) {
  return RefuseCommandLine(app, what, std::cerr);
}

int RefuseCommandLine(const CLI::App& app, const std::string& what, std::ostream& err) {
  err << app.get_name() << ": " << OneLine(what) << " (see --help)\n";
  return kExitUsage;
}

CLI::Option* AddDomainOption(CLI::App& app, int* domain_id, const std::string& when_absent) {
  CLI::Option* option =
      app.add_option("--domain", *domain_id,
                     "DDS domain id, 0 to " + std::to_string(kMaxDomainId) +
                         (when_absent.empty() ? std::string(" (required)")
                                              : " (default: " + when_absent + ")"))
          ->check(IntegerIn(0, kMaxDomainId));
  if (when_absent.empty()) option->required();
  return option;
}

CLI::Option* AddProfilesOption(CLI::App& app, std::string* profiles_file) {
  return app.add_option("--profiles", *profiles_file,
                        "Fast DDS XML profiles file (default: FASTRTPS_DEFAULT_PROFILES_FILE)");
}

CLI::Option* AddTransportOption(CLI::App& app, std::string* transport) {
  return app
      .add_option("--transport", *transport,
                  "participant profile; a set ROS_LOCALHOST_ONLY=1, "
                  "ROS_AUTOMATIC_DISCOVERY_RANGE or ROS_STATIC_PEERS replaces it")
      ->check(CLI::IsMember(TransportProfiles()))
      ->capture_default_str();
}

CLI::Validator FiniteWhere(std::function<bool(double)> keep, const std::string& rule) {
  return CLI::Validator(
      [keep = std::move(keep), rule](std::string& text) -> std::string {
        double v = 0.0;
        if (text::ParseFinite(text, &v) && keep(v)) return "";
        return "expected " + rule + ", got '" + text + "'";
      },
      "");
}

CLI::Validator Finite() {
  return FiniteWhere([](double) { return true; }, "a finite number");
}

CLI::Validator Positive() {
  return FiniteWhere([](double v) { return v > 0.0; }, "a finite number > 0");
}

CLI::Validator NonNegative() {
  return FiniteWhere([](double v) { return v >= 0.0; }, "a finite number >= 0");
}

CLI::Validator IntegerIn(long long lo, long long hi) {
  const std::string rule = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  return CLI::Validator(
      [lo, hi, rule](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ec != std::errc() || ptr != end || v < lo || v > hi) {
          return "expected " + rule + ", got '" + text + "'";
        }
        return "";
      },
      "");
}

CLI::Validator AtLeast(int min) { return IntegerIn(min, std::numeric_limits<int>::max()); }

CLI::Validator FiniteList(std::size_t count) {
  return CLI::Validator(
      [count](std::string& text) -> std::string {
        const std::vector<std::string> fields = text::Split(text, ',');
        double ignored = 0.0;
        const bool numbers = std::all_of(fields.begin(), fields.end(), [&](const std::string& f) {
          return text::ParseFinite(f, &ignored);
        });
        if (!numbers) return "expected comma-separated finite numbers, got '" + text + "'";
        if (count != 0 && fields.size() != count) {
          return "expected " + std::to_string(count) + " comma-separated numbers, got '" + text +
                 "'";
        }
        return "";
      },
      "");
}

std::vector<double> SplitFiniteList(const std::string& text) {
  std::vector<double> values;
  for (const std::string& field : text::Split(text, ',')) {
    double v = 0.0;
    if (text::ParseFinite(field, &v)) values.push_back(v);
  }
  return values;
}

}  // namespace xhmap::program
