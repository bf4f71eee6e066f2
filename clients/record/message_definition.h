#ifndef XHMAP_RECORD_MESSAGE_DEFINITION_H_
#define XHMAP_RECORD_MESSAGE_DEFINITION_H_

#include <functional>
#include <set>
#include <stdexcept>
#include <string>

namespace xhmap::record {

// A type whose definition, or one of whose dependencies' definitions, is
// not known; the message names it.
class UnknownMessageType : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The .msg text of "pkg/Type", or null when there is none.
using MessageTextLookup = std::function<const std::string*(const std::string& type)>;

// The message types a .msg text's fields use, as "pkg/Type" (a type
// written without a package is of 'package'); primitives are not types.
std::set<std::string> MessageDependencies(const std::string& text, const std::string& package);

// The schema data rosbag2 stores with encoding "ros2msg" for 'root_type'
// ("pkg/msg/Type" or "pkg/Type"): the root's .msg text, then, for each
// dependency not given yet, depth first in sorted order at each level, a
// line of 80 '=', a line "MSG: pkg/Type" and that type's text (after a
// newline that separates it from the text before). Throws
// UnknownMessageType.
std::string FullMessageDefinition(const std::string& root_type, const MessageTextLookup& lookup);
// The same from the definitions built into the program.
std::string FullMessageDefinition(const std::string& root_type);

}  // namespace xhmap::record

#endif  // XHMAP_RECORD_MESSAGE_DEFINITION_H_
