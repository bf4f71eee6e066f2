#include "services/common/mcap/crc32.h"

#include <array>

namespace xhmap::mcap {
namespace {

// Slicing by 4: table[k][b] is the CRC state change of byte b followed by k
// zero bytes, so four bytes are folded in per step.
using Tables = std::array<std::array<std::uint32_t, 256>, 4>;

Tables MakeTables() {
  Tables t{};
  for (std::uint32_t b = 0; b < 256; ++b) {
    std::uint32_t c = b;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    t[0][b] = c;
  }
  for (std::uint32_t b = 0; b < 256; ++b) {
    for (std::size_t k = 1; k < 4; ++k) t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xFFu];
  }
  return t;
}

const Tables& CrcTables() {
  static const Tables tables = MakeTables();
  return tables;
}

}  // namespace

void Crc32::Update(const std::uint8_t* data, std::size_t size) {
  const Tables& t = CrcTables();
  std::uint32_t c = state_;
  std::size_t i = 0;
  for (; i + 4 <= size; i += 4) {
    c ^= static_cast<std::uint32_t>(data[i]) | static_cast<std::uint32_t>(data[i + 1]) << 8 |
         static_cast<std::uint32_t>(data[i + 2]) << 16 |
         static_cast<std::uint32_t>(data[i + 3]) << 24;
    c = t[3][c & 0xFFu] ^ t[2][(c >> 8) & 0xFFu] ^ t[1][(c >> 16) & 0xFFu] ^ t[0][c >> 24];
  }
  for (; i < size; ++i) c = (c >> 8) ^ t[0][(c ^ data[i]) & 0xFFu];
  state_ = c;
}

std::uint32_t Crc32Of(const std::uint8_t* data, std::size_t size) {
  Crc32 crc;
  crc.Update(data, size);
  return crc.value();
}

}  // namespace xhmap::mcap
