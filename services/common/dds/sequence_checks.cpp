#include "services/common/dds/sequence_checks.h"

#include <cstdint>

namespace xhmap::dds {
namespace {

// The fewest bytes one serialized element can take: its size with empty
// strings and sequences, less the alignment padding it may not need.
template <typename Element>
std::size_t MinSerializedBytes() {
  const std::size_t size = Element::getCdrSerializedSize(Element(), 0);
  return size > 8 ? size - 8 : 1;
}

// Reads a sequence count and checks that 'count' elements of at least
// 'min_bytes' each fit in what is left of the payload.
bool CountFits(eprosima::fastcdr::Cdr& cdr, std::size_t length, std::size_t min_bytes,
               std::uint32_t& count) {
  cdr >> count;
  const std::size_t used = cdr.getSerializedDataLength();
  const std::size_t left = used <= length ? length - used : 0;
  return count <= left / min_bytes;
}

}  // namespace

bool SequencesFit(eprosima::fastcdr::Cdr& cdr, std::size_t length,
                  const xhmap_msgs::msg::dds_::ObstacleArray_*) {
  std_msgs::msg::dds_::Header_ header;
  header.deserialize(cdr);
  std::uint32_t count = 0;
  return CountFits(cdr, length, MinSerializedBytes<xhmap_msgs::msg::dds_::Obstacle_>(), count);
}

bool SequencesFit(eprosima::fastcdr::Cdr& cdr, std::size_t length,
                  const diagnostic_msgs::msg::dds_::DiagnosticArray_*) {
  namespace dm = diagnostic_msgs::msg::dds_;
  dm::DiagnosticArray_ scratch;
  scratch.header().deserialize(cdr);
  std::uint32_t statuses = 0;
  if (!CountFits(cdr, length, MinSerializedBytes<dm::DiagnosticStatus_>(), statuses)) return false;
  // Each status's key/value count, walking the statuses one by one (their
  // strings are bounded by Fast CDR).
  dm::KeyValue_ value;
  std::string text;
  for (std::uint32_t s = 0; s < statuses; ++s) {
    std::uint8_t level = 0;
    cdr >> level;
    cdr >> text;  // name
    cdr >> text;  // message
    cdr >> text;  // hardware_id
    std::uint32_t values = 0;
    if (!CountFits(cdr, length, MinSerializedBytes<dm::KeyValue_>(), values)) return false;
    for (std::uint32_t v = 0; v < values; ++v) value.deserialize(cdr);
  }
  return true;
}

}  // namespace xhmap::dds
