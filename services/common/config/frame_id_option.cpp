#include "services/common/config/frame_id_option.h"

#include "services/common/geometry/frames.h"

namespace xhmap::config {

std::string GetFrameId(const Dictionary& d, const std::string& key, const std::string& fallback) {
  const std::string frame_id = d.GetString(key, fallback);
  const std::string problem = geometry::FrameIdProblem(frame_id);
  if (!problem.empty()) throw d.Error(key, "got '" + frame_id + "', " + problem);
  return frame_id;
}

}  // namespace xhmap::config
