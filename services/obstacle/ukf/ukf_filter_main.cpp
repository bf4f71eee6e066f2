// xhmap-ukf-filter: filters "t,d,u" lines from standard input; see --help.
#include <iostream>
#include <string>
#include <vector>

#include "services/obstacle/ukf/filter_csv.h"

int main(int argc, char** argv) {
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
