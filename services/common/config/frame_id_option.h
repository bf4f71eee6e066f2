#ifndef XHMAP_CONFIG_FRAME_ID_OPTION_H_
#define XHMAP_CONFIG_FRAME_ID_OPTION_H_

#include <string>

#include "services/common/config/dictionary.h"

namespace xhmap::config {

// The frame id at 'key' of 'd', 'fallback' when absent. Throws ConfigError
// naming the key path and the value when it is not a frame id tf2 accepts
// (geometry::FrameIdProblem).
std::string GetFrameId(const Dictionary& d, const std::string& key, const std::string& fallback);

}  // namespace xhmap::config

#endif  // XHMAP_CONFIG_FRAME_ID_OPTION_H_
