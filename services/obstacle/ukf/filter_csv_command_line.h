#ifndef XHMAP_UKF_FILTER_CSV_COMMAND_LINE_H_
#define XHMAP_UKF_FILTER_CSV_COMMAND_LINE_H_

#include <string>

#include "services/obstacle/ukf/filter_csv.h"
#include "services/obstacle/ukf/sigma_points.h"

namespace CLI {
class App;
}  // namespace CLI

// The command lines of xhmap-ukf-filter and xhmap-ukf-sim (CLI11), kept
// apart from the filter's core so the core needs no command-line library.
namespace xhmap::ukf {

// What xhmap-ukf-filter's --help says before and after the options.
std::string FilterCsvDescription();
std::string FilterCsvFooter();

// Adds --scheme, --alpha, --beta and --kappa to 'app', parsed into
// 'options' (xhmap-ukf-sim has them too).
void AddSigmaPointOptions(CLI::App& app, SigmaPointOptions* options);

// Adds xhmap-ukf-filter's options to 'app', parsed into 'options', which
// must outlive 'app'.
void AddFilterCsvOptions(CLI::App& app, FilterCsvOptions* options);

}  // namespace xhmap::ukf

#endif  // XHMAP_UKF_FILTER_CSV_COMMAND_LINE_H_
