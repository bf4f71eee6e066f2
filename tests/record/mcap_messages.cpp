// Prints the grids, disparity frames and IMU samples of an MCAP recording,
// one line each, for run_record.py (scenario replay), read with McapReader:
//   GRID stamp=S.N size=WxH resolution=R origin=X,Y cells=HASH unknown=A free=B occupied=C
//   DISPARITY stamp=S.N size=WxH
//   IMU stamp=S.N
//   END messages=N end=data_end|truncated
// HASH is FNV-1a (64 bit) over the grid's cells, so two grids with the same
// hash and counts hold the same cells. Exit 0, 1 for a file McapReader
// refuses or a message that does not deserialize, 2 on bad arguments.
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>

#include "DisparityImagePubSubTypes.h"
#include "ImuPubSubTypes.h"
#include "OccupancyGridPubSubTypes.h"
#include "services/common/dds/checked_type.h"
#include "services/common/mcap/mcap_reader.h"

namespace {

constexpr std::uint32_t kMaxBytes = 64u << 20;

std::string Stamp(const builtin_interfaces::msg::dds_::Time_& t) {
  char text[32];
  std::snprintf(text, sizeof text, "%d.%09u", t.sec(), t.nanosec());
  return text;
}

template <typename PubSubType>
bool Decode(const xhmap::mcap::McapMessage& m, typename PubSubType::type& out) {
  if (xhmap::dds::DeserializeBytes<PubSubType>(m.data.data(), m.data.size(), out, kMaxBytes) ==
      xhmap::dds::Received::kOk) {
    return true;
  }
  std::cerr << "a " << m.channel->topic << " message does not deserialize (record at byte "
            << m.record_offset << ")\n";
  return false;
}

void PrintGrid(const nav_msgs::msg::dds_::OccupancyGrid_& g) {
  std::uint64_t hash = 14695981039346656037ull;
  std::uint64_t unknown = 0, free = 0, occupied = 0;
  for (const std::int8_t cell : g.data()) {
    hash = (hash ^ static_cast<std::uint8_t>(cell)) * 1099511628211ull;
    if (cell < 0) {
      ++unknown;
    } else if (cell == 0) {
      ++free;
    } else {
      ++occupied;
    }
  }
  std::printf(
      "GRID stamp=%s size=%ux%u resolution=%.6g origin=%.6g,%.6g cells=%016llx "
      "unknown=%llu free=%llu occupied=%llu\n",
      Stamp(g.header().stamp()).c_str(), g.info().width(), g.info().height(), g.info().resolution(),
      g.info().origin().position().x(), g.info().origin().position().y(),
      static_cast<unsigned long long>(hash), static_cast<unsigned long long>(unknown),
      static_cast<unsigned long long>(free), static_cast<unsigned long long>(occupied));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: xhmap_test_mcap_messages FILE.mcap\n";
    return 2;
  }
  try {
    xhmap::mcap::McapReader reader(argv[1]);
    xhmap::mcap::McapMessage m;
    std::uint64_t count = 0;
    nav_msgs::msg::dds_::OccupancyGrid_ grid;
    stereo_msgs::msg::dds_::DisparityImage_ disparity;
    sensor_msgs::msg::dds_::Imu_ imu;
    while (reader.Next(m)) {
      ++count;
      const std::string& type = m.schema != nullptr ? m.schema->name : "";
      if (type == "nav_msgs/msg/OccupancyGrid") {
        if (!Decode<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(m, grid)) return 1;
        PrintGrid(grid);
      } else if (type == "stereo_msgs/msg/DisparityImage") {
        if (!Decode<stereo_msgs::msg::dds_::DisparityImage_PubSubType>(m, disparity)) return 1;
        std::printf("DISPARITY stamp=%s size=%ux%u\n", Stamp(disparity.header().stamp()).c_str(),
                    disparity.image().width(), disparity.image().height());
      } else if (type == "sensor_msgs/msg/Imu") {
        if (!Decode<sensor_msgs::msg::dds_::Imu_PubSubType>(m, imu)) return 1;
        std::printf("IMU stamp=%s\n", Stamp(imu.header().stamp()).c_str());
      }
    }
    std::printf("END messages=%llu end=%s\n", static_cast<unsigned long long>(count),
                reader.end() == xhmap::mcap::McapEnd::kDataEnd ? "data_end" : "truncated");
  } catch (const xhmap::mcap::McapError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
