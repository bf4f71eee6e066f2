#include "clients/python/native/listener_conversions.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

namespace xhmap::listener {

namespace {

template <typename Time>
xhmap_listener_time ToTime(const Time& t) {
  return {t.sec(), t.nanosec()};
}

template <typename Header>
xhmap_listener_header ToHeader(const Header& h) {
  return {ToTime(h.stamp()), h.frame_id().c_str()};
}

template <typename Vector3>
void CopyXyz(const Vector3& v, double (&out)[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

// Quaternion in the header's order: x, y, z, w.
template <typename Quaternion>
void CopyXyzw(const Quaternion& q, double (&out)[4]) {
  out[0] = q.x();
  out[1] = q.y();
  out[2] = q.z();
  out[3] = q.w();
}

void CopyCovariance(const std::array<double, 9>& c, double (&out)[9]) {
  std::copy(c.begin(), c.end(), out);
}

}  // namespace

void Flatten(GridSample& sample) {
  const auto& m = sample.message;
  xhmap_listener_grid& v = sample.view;
  v.header = ToHeader(m.header());
  v.map_load_time = ToTime(m.info().map_load_time());
  v.resolution_m = m.info().resolution();
  v.width = m.info().width();
  v.height = m.info().height();
  CopyXyz(m.info().origin().position(), v.origin_position_m);
  CopyXyzw(m.info().origin().orientation(), v.origin_orientation);
  // Cells travel as octets and mean int8 values: the same bytes.
  v.data = reinterpret_cast<const int8_t*>(m.data().data());
  v.data_size = static_cast<uint32_t>(m.data().size());
}

void Flatten(TracksSample& sample) {
  const auto& m = sample.message;
  sample.obstacles.resize(m.obstacles().size());
  for (std::size_t i = 0; i < m.obstacles().size(); ++i) {
    const auto& o = m.obstacles()[i];
    xhmap_listener_obstacle& f = sample.obstacles[i];
    f.id = o.id();
    f.detection_count = o.detection_count();
    CopyXyz(o.position(), f.position_m);
    CopyCovariance(o.position_covariance(), f.position_covariance);
    CopyXyz(o.velocity(), f.velocity_mps);
    CopyCovariance(o.velocity_covariance(), f.velocity_covariance);
    CopyXyz(o.size(), f.size_m);
    f.age_s = o.age();
  }
  sample.view.header = ToHeader(m.header());
  sample.view.obstacles = sample.obstacles.data();
  sample.view.obstacle_count = static_cast<uint32_t>(sample.obstacles.size());
}

void Flatten(DiagnosticsSample& sample) {
  const auto& m = sample.message;
  std::size_t total = 0;
  for (const auto& s : m.status()) total += s.values().size();
  sample.values.resize(total);
  sample.status.resize(m.status().size());
  std::size_t next = 0;
  for (std::size_t i = 0; i < m.status().size(); ++i) {
    const auto& s = m.status()[i];
    xhmap_listener_diagnostic_status& f = sample.status[i];
    f.level = s.level();
    f.name = s.name().c_str();
    f.message = s.message().c_str();
    f.hardware_id = s.hardware_id().c_str();
    // 'values' is sized above and not resized again, so these pointers hold.
    f.values = sample.values.data() + next;
    f.value_count = static_cast<uint32_t>(s.values().size());
    for (const auto& kv : s.values()) {
      sample.values[next++] = {kv.key().c_str(), kv.value().c_str()};
    }
  }
  sample.view.header = ToHeader(m.header());
  sample.view.status = sample.status.data();
  sample.view.status_count = static_cast<uint32_t>(sample.status.size());
}

void Flatten(ImuSample& sample) {
  const auto& m = sample.message;
  xhmap_listener_imu& v = sample.view;
  v.header = ToHeader(m.header());
  CopyXyzw(m.orientation(), v.orientation);
  CopyCovariance(m.orientation_covariance(), v.orientation_covariance);
  CopyXyz(m.angular_velocity(), v.angular_velocity_radps);
  CopyCovariance(m.angular_velocity_covariance(), v.angular_velocity_covariance);
  CopyXyz(m.linear_acceleration(), v.linear_acceleration_mps2);
  CopyCovariance(m.linear_acceleration_covariance(), v.linear_acceleration_covariance);
}

}  // namespace xhmap::listener
