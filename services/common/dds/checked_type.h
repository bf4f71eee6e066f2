#ifndef XHMAP_DDS_CHECKED_TYPE_H_
#define XHMAP_DDS_CHECKED_TYPE_H_

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include "services/common/dds/sequence_checks.h"

namespace xhmap::dds {

// What became of the bytes of one received sample.
enum class Received {
  kOk,
  kMalformed,  // not a valid serialization of the type
  kOversized,  // more bytes than the reader accepts
};

// Samples a reader dropped before they reached the service.
struct ReceiveCounters {
  std::atomic<std::uint64_t> malformed{0};
  std::atomic<std::uint64_t> oversized{0};
};

// Deserializes one whole serialized payload (encapsulation included) into
// 'out' as the generated type support does, but never throws: bytes that do
// not deserialize (bad bool or enum bytes, truncation, a sequence claiming
// more elements than the payload can hold, an unknown encapsulation) are
// kMalformed, a payload above 'max_bytes' is kOversized and not looked at.
// On failure 'out' is reset, so a hostile sample leaves no memory behind.
template <typename PubSubType>
Received DeserializePayload(PubSubType& type,
                            eprosima::fastrtps::rtps::SerializedPayload_t& payload,
                            typename PubSubType::type& out, std::uint32_t max_bytes) {
  using Message = typename PubSubType::type;
  if (payload.length > max_bytes) {
    out = Message();
    return Received::kOversized;
  }
  bool ok = false;
  try {
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    // Fast CDR allows one element per remaining byte before it resizes a
    // sequence; for sequences of structs that is far more memory than the
    // payload. The checks bound every such count first.
    ok = SequencesFit(cdr, payload.length, static_cast<const Message*>(nullptr)) &&
         type.PubSubType::deserialize(&payload, &out);
  } catch (...) {
    ok = false;
  }
  if (ok) return Received::kOk;
  out = Message();
  return Received::kMalformed;
}

// The generated type support of PubSubType with DeserializePayload in place
// of its deserialize, which lets Fast CDR's exceptions escape from
// DataReader::take_next_sample (and leaves the sample in the history). When
// deserialize returns false Fast DDS removes the sample and goes on to the
// next one. Counts what it drops.
//
// A 'shared_bound' > 0 [bytes] declares the type bounded at that serialized
// size (the generated one of an unbounded type says 0): Fast DDS then lets
// endpoints of one host that both declare it exchange samples through the
// writer's shared memory pool (data sharing) instead of a transport, and a
// writer refuses samples above the bound. Other readers (ROS 2 nodes, other
// vendors, hosts) are served by the transport as before; the wire format
// and the type name do not change.
template <typename PubSubType>
class CheckedType : public PubSubType {
 public:
  using Message = typename PubSubType::type;

  explicit CheckedType(std::uint32_t shared_bound = 0) : shared_bound_(shared_bound) {
    if (shared_bound_ > 0) this->m_typeSize = shared_bound_;
  }

  bool is_bounded() const override { return shared_bound_ > 0; }
  std::uint32_t shared_bound() const { return shared_bound_; }

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    switch (DeserializePayload<PubSubType>(*this, *payload, *static_cast<Message*>(data),
                                           max_bytes_.load(std::memory_order_relaxed))) {
      case Received::kOk:
        return true;
      case Received::kMalformed:
        counters_.malformed.fetch_add(1, std::memory_order_relaxed);
        return false;
      case Received::kOversized:
        counters_.oversized.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    return false;
  }

  // The largest serialized sample readers of this type accept: the largest
  // any of them asked for (readers of one type on one participant share the
  // type support).
  void AcceptUpTo(std::uint32_t max_bytes) {
    std::uint32_t current = max_bytes_.load();
    if (!limited_.exchange(true)) {
      max_bytes_.store(max_bytes);
      return;
    }
    while (max_bytes > current && !max_bytes_.compare_exchange_weak(current, max_bytes)) {
    }
  }
  std::uint32_t max_bytes() const { return max_bytes_.load(); }

  const ReceiveCounters& counters() const { return counters_; }

 private:
  const std::uint32_t shared_bound_;
  std::atomic<bool> limited_{false};
  std::atomic<std::uint32_t> max_bytes_{std::numeric_limits<std::uint32_t>::max()};
  ReceiveCounters counters_;
};

// DeserializePayload over raw bytes (tests, fuzzing, files).
template <typename PubSubType>
Received DeserializeBytes(const std::uint8_t* data, std::size_t size,
                          typename PubSubType::type& out, std::uint32_t max_bytes) {
  if (size > max_bytes || size > std::numeric_limits<std::uint32_t>::max()) {
    out = typename PubSubType::type();
    return Received::kOversized;
  }
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  PubSubType type;
  return DeserializePayload<PubSubType>(type, payload, out, max_bytes);
}

}  // namespace xhmap::dds

#endif  // XHMAP_DDS_CHECKED_TYPE_H_
