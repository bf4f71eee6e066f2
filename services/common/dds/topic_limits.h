#ifndef XHMAP_DDS_TOPIC_LIMITS_H_
#define XHMAP_DDS_TOPIC_LIMITS_H_

#include <cstdint>

namespace xhmap::dds {

// The largest serialized samples the project's readers take by default,
// per topic [bytes]: generous for real data, small enough that a hostile
// writer cannot make a reader hold much.
constexpr std::uint32_t kGridMaxSampleBytes = (64u << 20) + (64u << 10);  // 8192 x 8192 cells
constexpr std::uint32_t kXhMapMaxSampleBytes = 1u << 20;
constexpr std::uint32_t kTracksMaxSampleBytes = 1u << 20;    // ~4500 obstacles
constexpr std::uint32_t kDiscMapMaxSampleBytes = 17u << 20;  // 4096 x 4096 mono8

// The obstacle service's grey-level obstacle map (sensor_msgs/Image mono8),
// as dds::TopicName takes it: without rt/ and the namespace.
inline constexpr const char* kDiscMapTopic = "obstacles/disc_map";
constexpr std::uint32_t kDiagnosticsMaxSampleBytes = 1u << 20;
constexpr std::uint32_t kImuMaxSampleBytes = 64u << 10;  // fixed fields and a frame id

// The largest disparity map the camera writes [bytes]: 1920 x 1200 32FC1 and
// 64 KB for the rest. It bounds the writer's shared memory pool (data
// sharing with the services of its host: history depth x this, of which
// only the pages written are resident); larger maps are refused.
constexpr std::uint32_t kDisparityMaxSampleBytes = 1920u * 1200u * 4u + (64u << 10);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_TOPIC_LIMITS_H_
