#include "services/common/grid_messages/grid_messages.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace xhmap::grid {

void ToOccupancyGridMessage(const OccupancyGrid& grid, const std_msgs::msg::dds_::Header_& header,
                            nav_msgs::msg::dds_::OccupancyGrid_& out) {
  out.header(header);
  out.info().map_load_time(header.stamp());
  out.info().resolution(static_cast<float>(grid.resolution_m));
  out.info().width(static_cast<std::uint32_t>(grid.width));
  out.info().height(static_cast<std::uint32_t>(grid.height));
  out.info().origin().position().x(grid.origin_x_m);
  out.info().origin().position().y(grid.origin_y_m);
  out.info().origin().position().z(0.0);
  out.info().origin().orientation().x(0.0);
  out.info().origin().orientation().y(0.0);
  out.info().origin().orientation().z(0.0);
  out.info().origin().orientation().w(1.0);
  out.data().resize(grid.data.size());
  std::memcpy(out.data().data(), grid.data.data(), grid.data.size());
}

bool FromOccupancyGridMessage(const nav_msgs::msg::dds_::OccupancyGrid_& msg, OccupancyGrid& out) {
  const std::size_t cells = static_cast<std::size_t>(msg.info().width()) * msg.info().height();
  if (cells == 0 || msg.data().size() != cells || !(msg.info().resolution() > 0.0f)) return false;
  out.resolution_m = msg.info().resolution();
  out.width = static_cast<int>(msg.info().width());
  out.height = static_cast<int>(msg.info().height());
  out.origin_x_m = msg.info().origin().position().x();
  out.origin_y_m = msg.info().origin().position().y();
  // Cells travel as octets and mean int8 values: the same bytes.
  out.data.assign(reinterpret_cast<const std::int8_t*>(msg.data().data()),
                  reinterpret_cast<const std::int8_t*>(msg.data().data()) + cells);
  return true;
}

void ToXHMapMessage(const XhMap& map, const geometry::StereoIntrinsics& camera,
                    const std_msgs::msg::dds_::Header_& header,
                    xhmap_msgs::msg::dds_::XHMap_& out) {
  const XhMapLayout& l = map.layout;
  out.header(header);
  out.bands(static_cast<std::uint32_t>(l.bands()));
  out.bins(static_cast<std::uint32_t>(l.bins()));
  out.band_width(static_cast<std::uint32_t>(l.bands() > 0 ? l.image_width() / l.bands() : 0));
  out.min_disparity(l.RangeLow());
  out.max_disparity(l.RangeHigh());
  out.f(static_cast<float>(camera.focal_px));
  out.t(static_cast<float>(camera.baseline_m));
  out.cx(static_cast<float>(camera.cx_px));
  out.counts().assign(map.counts.begin(), map.counts.end());
}

bool FromXHMapMessage(const xhmap_msgs::msg::dds_::XHMap_& msg, XhMap& out) {
  const std::size_t cells = static_cast<std::size_t>(msg.bands()) * msg.bins();
  if (cells == 0 || msg.counts().size() != cells || msg.band_width() == 0 ||
      !(msg.max_disparity() > msg.min_disparity())) {
    return false;
  }
  // The message carries bin edges; the layout takes bin centres.
  XhMapOptions options;
  options.band_count = static_cast<int>(msg.bands());
  options.bin_width_px = (msg.max_disparity() - msg.min_disparity()) / msg.bins();
  options.min_disparity_px = msg.min_disparity() + options.bin_width_px / 2;
  options.max_disparity_px = msg.max_disparity() - options.bin_width_px / 2;
  try {
    out.Reset(XhMapLayout(options, static_cast<int>(msg.bands() * msg.band_width())));
  } catch (const std::invalid_argument&) {
    return false;
  }
  if (static_cast<std::size_t>(out.layout.cells()) != cells) return false;
  out.counts.assign(msg.counts().begin(), msg.counts().end());
  return true;
}

}  // namespace xhmap::grid
