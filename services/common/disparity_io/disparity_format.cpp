#include "services/common/disparity_io/disparity_format.h"

#include <stdexcept>

namespace xhmap::io {

DisparityFormat ParseDisparityFormat(const std::string& name) {
  if (name == "auto") return DisparityFormat::kAuto;
  if (name == "plain8") return DisparityFormat::kPlain8;
  if (name == "plain16") return DisparityFormat::kPlain16;
  if (name == "kitti") return DisparityFormat::kKitti16;
  if (name == "pfm") return DisparityFormat::kPfm;
  throw std::invalid_argument("unknown disparity format '" + name +
                              "' (expected auto, plain8, plain16, kitti or pfm)");
}

}  // namespace xhmap::io
