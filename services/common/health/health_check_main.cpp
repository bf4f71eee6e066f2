// xhmap-health: the container health check of a service.
//
//   xhmap-health [--file PATH] [--max-age S]
//
// Reads the status file a service writes with every diagnostics report
// (XHMAP_HEALTH_FILE, see services/common/service/diagnostics.h) and says
// on one line whether the service is healthy: the last status is at most S
// seconds old and its level is OK or WARN.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "services/common/health/health_file.h"
#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"

namespace {

constexpr char kFileVariable[] = "XHMAP_HEALTH_FILE";
// Five diagnostics periods of 1 s: a service late by a few reports on a
// loaded machine is still alive.
constexpr double kDefaultMaxAgeS = 5.0;

constexpr char kDescription[] =
    "Exit status 0 when the service that writes the status file is healthy (its last\n"
    "diagnostics status at most --max-age seconds old, level OK or WARN), 1 when it\n"
    "is not or the file is missing or garbled, 2 on bad arguments.";

int Check(int argc, char** argv) {
  CLI::App app(kDescription, "xhmap-health");
  const char* from_environment = std::getenv(kFileVariable);
  std::string path = from_environment != nullptr ? from_environment : "";
  double max_age_s = kDefaultMaxAgeS;
  app.add_option("--file", path, std::string("the status file (default: $") + kFileVariable + ")");
  app.add_option("--max-age", max_age_s, "the oldest a healthy status may be [s]")
      ->capture_default_str()
      ->check(xhmap::program::Positive());
  if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
  if (path.empty()) {
    return xhmap::program::RefuseCommandLine(
        app, std::string("no status file: give --file or set ") + kFileVariable);
  }
  const double now_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const auto verdict = xhmap::health::JudgeFile(path, now_s, max_age_s);
  std::printf("%s: %s\n", verdict.healthy ? "healthy" : "unhealthy", verdict.reason.c_str());
  return verdict.healthy ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-health", 1, [&] { return Check(argc, argv); });
}
