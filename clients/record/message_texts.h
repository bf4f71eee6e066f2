#ifndef XHMAP_RECORD_MESSAGE_TEXTS_H_
#define XHMAP_RECORD_MESSAGE_TEXTS_H_

#include <map>
#include <string>

namespace xhmap::record {

// The ROS 2 .msg definitions built into the program, by "pkg/Type": the
// standard types of clients/record/msg/ and the project's own of
// clients/ros2/xhmap_msgs/msg/ (tests/idl/msg_matches_idl.py checks both
// against idl/).
const std::map<std::string, std::string>& BuiltInMessageTexts();

}  // namespace xhmap::record

#endif  // XHMAP_RECORD_MESSAGE_TEXTS_H_
