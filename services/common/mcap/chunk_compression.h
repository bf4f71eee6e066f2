#ifndef XHMAP_RECORD_CHUNK_COMPRESSION_H_
#define XHMAP_RECORD_CHUNK_COMPRESSION_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace xhmap::mcap {

// How the records of a chunk are compressed: MCAP's well-known formats, a
// zstd frame or an LZ4 frame (not raw LZ4 blocks).
enum class Compression { kNone, kLz4, kZstd };

// The Chunk record's compression field: "", "lz4", "zstd".
std::string CompressionField(Compression compression);
// The command-line name: "none", "lz4", "zstd".
std::string CompressionName(Compression compression);
// The compression a command-line name stands for, or nothing.
std::optional<Compression> CompressionFromName(const std::string& name);

class CompressionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Compresses 'size' bytes into 'out' (resized to the compressed size).
// kNone copies. Throws CompressionError.
void Compress(Compression compression, const std::uint8_t* data, std::size_t size,
              std::vector<std::uint8_t>& out);

// Decompresses into 'out', which must come out 'uncompressed_size' bytes
// long (a chunk states it); throws CompressionError otherwise.
void Decompress(Compression compression, const std::uint8_t* data, std::size_t size,
                std::size_t uncompressed_size, std::vector<std::uint8_t>& out);

}  // namespace xhmap::mcap

#endif  // XHMAP_RECORD_CHUNK_COMPRESSION_H_
