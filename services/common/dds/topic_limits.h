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

// The largest serialized DisparityImage of a width x height 32FC1 map
// [bytes]: its pixels and 64 KB for the rest. The camera bounds its writer
// with its own geometry's: that sizes the writer's shared memory pool (data
// sharing with the services of its host: history depth x this).
constexpr std::uint32_t DisparitySampleBytes(std::uint32_t width, std::uint32_t height) {
  return width * height * 4u + (64u << 10);
}
// The benchmarks' 1920 x 1200 bound.
constexpr std::uint32_t kDisparityMaxSampleBytes = DisparitySampleBytes(1920, 1200);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_TOPIC_LIMITS_H_
