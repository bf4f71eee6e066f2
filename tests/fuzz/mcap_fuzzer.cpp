// An MCAP file as the camera and tilt services' replay and the offline
// tools read it: McapReader front to back, then once more after Rewind.
// The documented failure is McapError; anything else escaping, a message
// without its channel, a message larger than the file, or a second pass
// that differs from the first, is a finding.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "services/common/mcap/mcap_reader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

// Bounds what one input may make the reader hold; the default (1 GiB) is
// for real recordings.
constexpr std::uint64_t kMaxChunkBytes = 16u << 20;

// Reads to the end; returns the messages' log times, or nothing on McapError.
std::optional<std::vector<std::uint64_t>> Pass(xhmap::mcap::McapReader& reader) {
  std::vector<std::uint64_t> times;
  xhmap::mcap::McapMessage message;
  try {
    while (reader.Next(message)) {
      XHMAP_FUZZ_CHECK(message.channel != nullptr);
      XHMAP_FUZZ_CHECK(message.data.size() <= reader.file_size());
      if (message.schema != nullptr) XHMAP_FUZZ_CHECK(message.schema->id != 0);
      XHMAP_FUZZ_CHECK(reader.position() <= reader.file_size());
      times.push_back(message.log_time);
    }
  } catch (const xhmap::mcap::McapError&) {
    XHMAP_FUZZ_CHECK(reader.end() == xhmap::mcap::McapEnd::kError);
    return std::nullopt;
  }
  XHMAP_FUZZ_CHECK(reader.end() == xhmap::mcap::McapEnd::kDataEnd ||
                   reader.end() == xhmap::mcap::McapEnd::kTruncated);
  return times;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static xhmap::fuzz::ScratchFile file(".mcap");
  const std::string& path = file.Write(data, size);
  xhmap::mcap::McapReaderOptions options;
  options.max_chunk_bytes = kMaxChunkBytes;
  std::optional<xhmap::mcap::McapReader> reader;
  try {
    reader.emplace(path, options);
  } catch (const xhmap::mcap::McapError&) {
    return 0;
  }
  const auto first = Pass(*reader);
  reader->Rewind();
  const auto second = Pass(*reader);
  XHMAP_FUZZ_CHECK(first.has_value() == second.has_value());
  if (first) XHMAP_FUZZ_CHECK(*first == *second);
  return 0;
}
