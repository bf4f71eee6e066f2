// xhmap-ukf-filter: filters "t,d,u" lines from standard input; see --help.
#include <iostream>
#include <string>
#include <vector>

#include "services/common/program/guarded_main.h"
#include "services/obstacle/ukf/filter_csv.h"

namespace {

// Exit status for any other failure (out of memory, ...); see --help.
constexpr int kExitOtherError = 3;

int Main(int argc, char** argv) {
  using namespace xhmap::ukf;
  try {
    FilterCsvOptions options;
    if (!ParseFilterCsvArguments(std::vector<std::string>(argv + 1, argv + argc), &options)) {
      std::cout << FilterCsvUsage();
      return 0;
    }
    const int refused = RunFilterCsv(options, std::cin, std::cout, std::cerr);
    return refused > 0 ? 1 : 0;
  } catch (const UsageError& e) {
    std::cerr << "xhmap-ukf-filter: " << e.what() << " (see --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "xhmap-ukf-filter: " << e.what() << '\n';
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  return xhmap::program::GuardedMain("xhmap-ukf-filter", kExitOtherError,
                                     [&] { return Main(argc, argv); });
}
