#ifndef XHMAP_RECORD_MCAP_WRITER_H_
#define XHMAP_RECORD_MCAP_WRITER_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "services/common/mcap/chunk_compression.h"
#include "services/common/mcap/crc32.h"
#include "services/common/mcap/mcap_records.h"
#include "services/common/mcap/output_file.h"

namespace xhmap::mcap {

struct McapWriterOptions {
  std::string profile = "ros2";
  std::string library = "xhmap-record";
  Compression compression = Compression::kZstd;
  // A chunk is closed once its uncompressed records reach this size [bytes]
  // (a larger message makes a chunk of its own).
  std::size_t chunk_size = 4u << 20;
};

// Writes an indexed, chunked MCAP file: magic and header, then chunks, each
// followed by one Message Index record per channel it holds; on Close a
// Data End record, the summary (schemas, channels, statistics, chunk
// indexes), the summary offsets, the footer and the magic.
//
// Schema and Channel records go into the chunk being filled when they are
// added, and each chunk is written whole with its indexes as it closes, so
// a file cut off at any point (the process killed) holds every complete
// chunk before the cut with the records needed to decode it. Memory: one
// chunk, its compressed copy, its message indexes and one Chunk Index per
// chunk written. Not thread-safe.
class McapWriter {
 public:
  // Creates 'path' and writes the magic and the header. Throws OutputError.
  McapWriter(const std::string& path, const McapWriterOptions& options);
  // Closes the file as Close() does if that has not happened; errors are
  // then lost (call Close to see them).
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids count from 1 in the order of the calls.
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});

  // Appends one message to the open chunk, closing the chunk once it is
  // full. Times are nanoseconds. Throws OutputError or CompressionError.
  void Write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
             std::uint64_t publish_time, const std::uint8_t* data, std::size_t size);

  // Writes the open chunk, the summary and the footer, and closes the file.
  // Throws OutputError or CompressionError; a second call does nothing.
  void Close();

  std::uint64_t message_count() const { return statistics_.message_count; }
  // Bytes in the file so far (the open chunk is not).
  std::uint64_t bytes_written() const { return file_.size(); }
  std::uint32_t chunk_count() const { return statistics_.chunk_count; }

 private:
  void FlushChunk();
  void Emit(const std::uint8_t* data, std::size_t size);

  McapWriterOptions options_;
  OutputFile file_;
  bool closed_ = false;
  Crc32 data_crc_;  // of every byte from the start of the file
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk.
  std::vector<std::uint8_t> records_;
  std::map<std::uint16_t, std::vector<MessageIndexEntry>> message_indexes_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  // Reused between chunks.
  std::vector<std::uint8_t> compressed_;
  std::vector<std::uint8_t> scratch_;
};

}  // namespace xhmap::mcap

#endif  // XHMAP_RECORD_MCAP_WRITER_H_
