#include "services/common/dds/endpoints.h"

#include <algorithm>
#include <limits>

namespace xhmap::dds {

namespace edds = eprosima::fastdds::dds;

std::uint32_t SampleBytes(std::uint64_t payload_bytes, std::uint64_t extra_bytes) {
  const std::uint64_t max = std::numeric_limits<std::uint32_t>::max();
  return static_cast<std::uint32_t>(std::min(max, std::min(max, payload_bytes) + extra_bytes));
}

void ApplyLimits(const ReaderLimits& limits, edds::DataReaderQos& qos) {
  if (limits.max_samples > 0) {
    if (qos.history().kind == edds::KEEP_LAST_HISTORY_QOS) {
      qos.history().depth = std::min(qos.history().depth, limits.max_samples);
    }
    qos.resource_limits().max_samples = limits.max_samples;
    qos.resource_limits().max_samples_per_instance = limits.max_samples;
    qos.resource_limits().allocated_samples =
        std::min(qos.resource_limits().allocated_samples, limits.max_samples);
  }
  if (limits.max_writers > 0) {
    qos.reader_resource_limits().matched_publisher_allocation.maximum =
        static_cast<std::size_t>(limits.max_writers);
  }
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_RESERVE_MEMORY_MODE;
}

}  // namespace xhmap::dds
