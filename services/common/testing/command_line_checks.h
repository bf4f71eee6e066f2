#ifndef XHMAP_TESTING_COMMAND_LINE_CHECKS_H_
#define XHMAP_TESTING_COMMAND_LINE_CHECKS_H_

#include <string>
#include <vector>

namespace xhmap::testing {

// A command line a program must refuse, and the option its message names.
struct BadCommandLine {
  std::string args;
  std::string option;
};

// What every program's command line promises (see
// services/common/program/command_line.h): --help exits 0 and names each of
// 'options'; an unknown option after 'required' (the arguments the program
// cannot do without) exits 2 with one line naming it; each of 'bad' exits 2
// with one line naming its option. Reports failures as gtest failures.
void ExpectCommandLineConventions(const std::string& binary, const std::string& required,
                                  const std::vector<std::string>& options,
                                  const std::vector<BadCommandLine>& bad);

}  // namespace xhmap::testing

#endif  // XHMAP_TESTING_COMMAND_LINE_CHECKS_H_
