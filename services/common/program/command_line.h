#ifndef XHMAP_PROGRAM_COMMAND_LINE_H_
#define XHMAP_PROGRAM_COMMAND_LINE_H_

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

// What every program's command line shares: CLI11 with the project's exit
// statuses and messages, and the options several programs have.
namespace xhmap::program {

// Exit status after a command line that cannot be used.
inline constexpr int kExitUsage = 2;

// The largest DDS domain id: above it the RTPS port formula leaves the valid
// port range.
inline constexpr int kMaxDomainId = 232;

// The participant profiles of qos_profiles/, the values of --transport.
const std::vector<std::string>& TransportProfiles();

// Parses argv into 'app'. Returns std::nullopt when the program goes on,
// otherwise the status main() returns: 0 after --help (written to 'out'),
// kExitUsage after a bad command line, reported on 'err' as the one line
// "<program>: <what, naming the option> (see --help)". An option of one
// value given twice takes the last, as the programs' parsers always did.
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv);
std::optional<int> ParseCommandLine(CLI::App& app, int argc, const char* const* argv,
                                    std::ostream& out, std::ostream& err);

// The same for the arguments after the program name, in order.
std::optional<int> ParseArguments(CLI::App& app, std::vector<std::string> args, std::ostream& out,
                                  std::ostream& err);

// Reports a command line that parsed but cannot be used ('what' names the
// option) the way ParseCommandLine reports one that does not parse; returns
// kExitUsage.
int RefuseCommandLine(const CLI::App& app, const std::string& what);
int RefuseCommandLine(const CLI::App& app, const std::string& what, std::ostream& err);

// Shared options. Each leaves its variable as it is when the option is absent.
// --domain N: a DDS domain id in [0, kMaxDomainId]; 'when_absent' says what
// the program does without it (e.g. "ROS_DOMAIN_ID"), empty: required.
CLI::Option* AddDomainOption(CLI::App& app, int* domain_id, const std::string& when_absent);
// --profiles FILE: a Fast DDS XML profiles file.
CLI::Option* AddProfilesOption(CLI::App& app, std::string* profiles_file);
// --transport NAME: one of TransportProfiles().
CLI::Option* AddTransportOption(CLI::App& app, std::string* transport);

// NAME: one of the keys of 'choices'; 'value' gets the key's value.
template <typename T>
CLI::Option* AddChoiceOption(CLI::App& app, const std::string& name,
                             const std::map<std::string, T>& choices, T* value,
                             const std::string& description) {
  return app
      .add_option_function<std::string>(
          name, [choices, value](const std::string& key) { *value = choices.at(key); }, description)
      ->check(CLI::IsMember(choices));
}

// Validators for what CLI11 converts too generously (it reads "nan", "inf"
// and "1e999" as doubles): one finite number for which 'keep' holds, the
// message saying "expected <rule>"; any finite number; one > 0 or >= 0.
CLI::Validator FiniteWhere(std::function<bool(double)> keep, const std::string& rule);
CLI::Validator Finite();
CLI::Validator Positive();
CLI::Validator NonNegative();
// The whole text an integer in [lo, hi]; one from 'min' up.
CLI::Validator IntegerIn(long long lo, long long hi);
CLI::Validator AtLeast(int min);
// Comma-separated finite numbers, exactly 'count' of them unless 'count' is 0.
CLI::Validator FiniteList(std::size_t count = 0);

// The numbers of a text FiniteList() accepted.
std::vector<double> SplitFiniteList(const std::string& text);

}  // namespace xhmap::program

#endif  // XHMAP_PROGRAM_COMMAND_LINE_H_
