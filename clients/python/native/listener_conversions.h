#ifndef XHMAP_CLIENTS_PYTHON_NATIVE_LISTENER_CONVERSIONS_H_
#define XHMAP_CLIENTS_PYTHON_NATIVE_LISTENER_CONVERSIONS_H_

#include <vector>

#include "DiagnosticArrayPubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "ObstacleArrayPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "clients/python/native/xhmap_listener.h"

// The one place that knows how a received DDS message maps onto the flat C
// structs of xhmap_listener.h. A sample holds the message as DDS delivered
// it and the view that points into it; Flatten() refreshes the view after
// the message changed. The view borrows the message's strings and buffers
// (no second copy of grid cells), so a sample never moves or copies.
namespace xhmap::listener {

struct GridSample {
  GridSample() = default;
  GridSample(const GridSample&) = delete;
  GridSample& operator=(const GridSample&) = delete;

  nav_msgs::msg::dds_::OccupancyGrid_ message;
  xhmap_listener_grid view{};
};

struct TracksSample {
  TracksSample() = default;
  TracksSample(const TracksSample&) = delete;
  TracksSample& operator=(const TracksSample&) = delete;

  xhmap_msgs::msg::dds_::ObstacleArray_ message;
  std::vector<xhmap_listener_obstacle> obstacles;
  xhmap_listener_tracks view{};
};

struct DiagnosticsSample {
  DiagnosticsSample() = default;
  DiagnosticsSample(const DiagnosticsSample&) = delete;
  DiagnosticsSample& operator=(const DiagnosticsSample&) = delete;

  diagnostic_msgs::msg::dds_::DiagnosticArray_ message;
  std::vector<xhmap_listener_diagnostic_status> status;
  // The key/value pairs of every status, one after the other.
  std::vector<xhmap_listener_key_value> values;
  xhmap_listener_diagnostics view{};
};

struct ImuSample {
  ImuSample() = default;
  ImuSample(const ImuSample&) = delete;
  ImuSample& operator=(const ImuSample&) = delete;

  sensor_msgs::msg::dds_::Imu_ message;
  xhmap_listener_imu view{};
};

// Each fills sample.view (and its element arrays) from sample.message. An
// empty sequence gives a count of 0 and a pointer that must not be read.
void Flatten(GridSample& sample);
void Flatten(TracksSample& sample);
void Flatten(DiagnosticsSample& sample);
void Flatten(ImuSample& sample);

}  // namespace xhmap::listener

#endif  // XHMAP_CLIENTS_PYTHON_NATIVE_LISTENER_CONVERSIONS_H_
