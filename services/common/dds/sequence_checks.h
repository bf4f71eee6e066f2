#ifndef XHMAP_DDS_SEQUENCE_CHECKS_H_
#define XHMAP_DDS_SEQUENCE_CHECKS_H_

#include <cstddef>

#include <fastcdr/Cdr.h>

#include "DiagnosticArray.h"
#include "ObstacleArray.h"

namespace xhmap::dds {

// Bounds the element counts of a received message's sequences of structs
// against the bytes that follow them, before anything is resized. 'cdr' is
// just past the encapsulation of a payload of 'length' bytes and may be
// left anywhere. False when a count claims more elements than the payload
// can hold, or the bytes end early.
//
// Sequences of primitives, octets and strings need no check (Fast CDR
// checks those against the remaining bytes, and their elements take at
// most a few times their encoded size); this is the default.
template <typename Message>
bool SequencesFit(eprosima::fastcdr::Cdr& /*cdr*/, std::size_t /*length*/,
                  const Message* /*type*/) {
  return true;
}
bool SequencesFit(eprosima::fastcdr::Cdr& cdr, std::size_t length,
                  const xhmap_msgs::msg::dds_::ObstacleArray_* type);
bool SequencesFit(eprosima::fastcdr::Cdr& cdr, std::size_t length,
                  const diagnostic_msgs::msg::dds_::DiagnosticArray_* type);

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_SEQUENCE_CHECKS_H_
