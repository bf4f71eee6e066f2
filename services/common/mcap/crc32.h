#ifndef XHMAP_RECORD_CRC32_H_
#define XHMAP_RECORD_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace xhmap::mcap {

// The CRC-32 of zlib, PNG and MCAP (reflected polynomial 0xEDB88320, initial
// value and final xor 0xFFFFFFFF), computed incrementally:
//   Crc32 crc; crc.Update(a, n); crc.Update(b, m); crc.value()
// equals the CRC of a followed by b.
class Crc32 {
 public:
  void Update(const std::uint8_t* data, std::size_t size);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

// The CRC-32 of one buffer.
std::uint32_t Crc32Of(const std::uint8_t* data, std::size_t size);

}  // namespace xhmap::mcap

#endif  // XHMAP_RECORD_CRC32_H_
