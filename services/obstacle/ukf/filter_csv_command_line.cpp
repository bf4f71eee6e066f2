#include "services/obstacle/ukf/filter_csv_command_line.h"

#include <vector>

#include "services/common/program/command_line.h"

namespace xhmap::ukf {

std::string FilterCsvDescription() {
  return R"(Filters stereo measurements with the unscented Kalman filter:
  xhmap-ukf-filter --focal PX --baseline M [options] < in.csv > out.csv
Input lines are "t,d,u": time [s], disparity d [px] (> 0), column u [px]; an
optional header line, blank lines and '#' comments are skipped. Output: a
header, then per input line t, the posterior state and the posterior
covariance row-major, 17 significant digits. The measurement model is
d = f B / Z, u = f X / Z + cx.)";
}

std::string FilterCsvFooter() {
  return R"(Each line is one predict + update. dt is t minus the previous line's t, and 0
for the first line, whose prediction then only adds Q.

Exit status: 0 done; 1 the filter refused a step (reported on standard error
with its line number; that row holds the state the filter kept); 2 bad
arguments or a bad input line (the message names the option or line); 3 any
other error (out of memory, ...; the message says which).)";
}

void AddSigmaPointOptions(CLI::App& app, SigmaPointOptions* options) {
  program::AddChoiceOption(app, "--scheme",
                           {{"simon", SigmaScheme::kSimon},
                            {"julier", SigmaScheme::kJulier},
                            {"merwe", SigmaScheme::kMerwe}},
                           &options->scheme,
                           "sigma points (default simon: 2n points, weights 1/(2n))");
  app.add_option("--alpha", options->alpha, "merwe: alpha (default 1)")->check(program::Finite());
  app.add_option("--beta", options->beta, "merwe: beta (default 2)")->check(program::Finite());
  app.add_option("--kappa", options->kappa, "merwe and julier: kappa (default 0)")
      ->check(program::Finite());
}

void AddFilterCsvOptions(CLI::App& app, FilterCsvOptions* options) {
  using program::Finite;
  using program::FiniteList;
  using program::SplitFiniteList;
  app.add_option("--focal", options->camera.focal_px, "focal length [px]")
      ->required()
      ->type_name("PX")
      ->check(Finite());
  app.add_option("--baseline", options->camera.baseline_m, "baseline [m]")
      ->required()
      ->type_name("M")
      ->check(Finite());
  app.add_option("--cx", options->camera.cx_px,
                 "principal point column [px] (default 0: u measured from the optical axis, as "
                 "in the paper)")
      ->type_name("PX")
      ->check(Finite());
  program::AddChoiceOption(app, "--model",
                           {{"const-position", FilterModel::kConstantPosition},
                            {"const-velocity", FilterModel::kConstantVelocity}},
                           &options->model,
                           "state [Z, X] or [X, Z, vX, vZ] (default const-position)");
  AddSigmaPointOptions(app, &options->sigma_points);
  // Diagonals, comma-separated, in state order.
  const auto list = [&app](const char* name, std::vector<double>* values, const char* what) {
    app.add_option_function<std::string>(
           name, [values](const std::string& text) { *values = SplitFiniteList(text); }, what)
        ->type_name("A,B,...")
        ->check(FiniteList());
  };
  list("--q", &options->q,
       "process noise diagonal, added once per step whatever dt is (default const-position "
       "1e-6,1e-6 [m^2]; const-velocity 1e-4,1e-4,1e-2,1e-2)");
  list("--r", &options->r, "variances of d and u [px^2] (default 0.1,0.1)");
  list("--x0", &options->x0,
       "initial state (default: triangulated from the first measurement, velocities 0)");
  list("--p0", &options->p0,
       "initial covariance diagonal (default const-position 1e-2,1e-2; const-velocity 1,1,1,1)");
}

}  // namespace xhmap::ukf
