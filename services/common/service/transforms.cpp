#include "services/common/service/transforms.h"

#include "services/common/service/diagnostics.h"

namespace xhmap::service {

void FillTransform(const std::string& parent, const std::string& child,
                   const geometry::RigidTransform& t, double stamp_s,
                   geometry_msgs::msg::dds_::TransformStamped_& out) {
  SetStamp(out.header().stamp(), stamp_s);
  out.header().frame_id(parent);
  out.child_frame_id(child);
  out.transform().translation().x(t.translation_m.x());
  out.transform().translation().y(t.translation_m.y());
  out.transform().translation().z(t.translation_m.z());
  const Eigen::Quaterniond q = t.rotation.normalized();
  out.transform().rotation().x(q.x());
  out.transform().rotation().y(q.y());
  out.transform().rotation().z(q.z());
  out.transform().rotation().w(q.w());
}

}  // namespace xhmap::service
