#ifndef XHMAP_SERVICE_TRANSFORMS_H_
#define XHMAP_SERVICE_TRANSFORMS_H_

#include <string>

#include "TransformStampedPubSubTypes.h"
#include "services/common/geometry/frames.h"

namespace xhmap::service {

// Writes 't' as a geometry_msgs/TransformStamped from 'parent' to 'child',
// stamped 'stamp_s' [s since the epoch]: what the services publish on
// rt/tf_static.
void FillTransform(const std::string& parent, const std::string& child,
                   const geometry::RigidTransform& t, double stamp_s,
                   geometry_msgs::msg::dds_::TransformStamped_& out);

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_TRANSFORMS_H_
