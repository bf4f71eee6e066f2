// Bytes of an rt/diagnostics sample: deserialization, then the Python
// listener's view of it (Flatten), read the way Python reads it: every
// string through its pointer, every key/value pair of every status.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "DiagnosticArrayPubSubTypes.h"
#include "clients/python/native/listener_conversions.h"
#include "services/common/dds/checked_type.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xhmap::listener::DiagnosticsSample sample;
  if (xhmap::dds::DeserializeBytes<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(
          data, size, sample.message, xhmap::fuzz::kMaxSampleBytes) != xhmap::dds::Received::kOk) {
    return 0;
  }
  xhmap::listener::Flatten(sample);
  const xhmap_listener_diagnostics& v = sample.view;
  const auto& status = sample.message.status();
  XHMAP_FUZZ_CHECK(v.status_count == status.size());
  std::size_t chars = std::strlen(v.header.frame_id);
  for (std::uint32_t i = 0; i < v.status_count; ++i) {
    const xhmap_listener_diagnostic_status& s = v.status[i];
    XHMAP_FUZZ_CHECK(s.level == status[i].level());
    XHMAP_FUZZ_CHECK(s.value_count == status[i].values().size());
    chars += std::strlen(s.name) + std::strlen(s.message) + std::strlen(s.hardware_id);
    for (std::uint32_t k = 0; k < s.value_count; ++k) {
      XHMAP_FUZZ_CHECK(std::strcmp(s.values[k].key, status[i].values()[k].key().c_str()) == 0);
      chars += std::strlen(s.values[k].key) + std::strlen(s.values[k].value);
    }
  }
  xhmap::fuzz::Keep(chars);
  return 0;
}
