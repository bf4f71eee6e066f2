// xhmap-ukf-filter: filters "t,d,u" lines from standard input; see --help.
#include <iostream>

#include "services/common/program/command_line.h"
#include "services/common/program/guarded_main.h"
#include "services/obstacle/ukf/filter_csv.h"
#include "services/obstacle/ukf/filter_csv_command_line.h"

namespace {

// Exit status for any other failure (out of memory, ...); see --help.
constexpr int kExitOtherError = 3;

int Main(int argc, char** argv) {
  using namespace xhmap::ukf;
  try {
    FilterCsvOptions options;
    CLI::App app(FilterCsvDescription(), "xhmap-ukf-filter");
    app.footer(FilterCsvFooter());
    AddFilterCsvOptions(app, &options);
    if (const auto status = xhmap::program::ParseCommandLine(app, argc, argv)) return *status;
    const int refused = RunFilterCsv(options, std::cin, std::cout, std::cerr);
    return refused > 0 ? 1 : 0;
  } catch (const UsageError& e) {
    std::cerr << "xhmap-ukf-filter: " << e.what() << " (see --help)\n";
    return xhmap::program::kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "xhmap-ukf-filter: " << e.what() << '\n';
    return xhmap::program::kExitUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-ukf-filter", kExitOtherError,
                                     [&] { return Main(argc, argv); });
}
