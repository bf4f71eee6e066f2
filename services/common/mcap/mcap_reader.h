#ifndef XHMAP_MCAP_MCAP_READER_H_
#define XHMAP_MCAP_MCAP_READER_H_

#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "services/common/mcap/mcap_records.h"

// Reads the messages of an MCAP file (version 0) front to back, as
// xhmap-record and rosbag2's MCAP storage write them.
//
//   McapReader reader("run.mcap");
//   McapMessage message;
//   while (reader.Next(message)) Use(message.channel->topic, message.data);
//   if (reader.end() == McapEnd::kTruncated) Warn(reader.end_detail());
//
// What it reads: the magic, the Header (it must come first), then the data
// section record by record up to Data End (or a Footer): Schema, Channel and
// Message records, also inside Chunks (compression "", "lz4" or "zstd"; the
// uncompressed size must match, and the records' CRC when it is nonzero).
// Every other record (Message Index, Chunk Index, Attachment, Metadata,
// Statistics, opcodes it does not know) is skipped by its length, as the
// specification asks. The summary section is not read: a file cut off
// before its summary reads the same as a whole one. The Data End record's
// data-section CRC is not checked; the chunk CRCs cover the messages.
//
// Order: messages come in file order, which is log-time order in files from
// xhmap-record and rosbag2 (both write each message as it arrives).
//
// Hostile files: every length is checked against what holds it (the file,
// the chunk, the record) before anything is allocated or read, a chunk may
// not decompress to more than 'max_chunk_bytes', and no record outside a
// chunk may be longer than that either. A record that runs past the end of
// the file is what a killed recorder leaves: Next() then returns false with
// end() == kTruncated, having returned every message before it. Anything
// else wrong is a McapError naming the file, the offset and the problem.
namespace xhmap::mcap {

struct McapReaderOptions {
  // The largest uncompressed chunk, and the largest record outside a chunk,
  // that the reader holds in memory [bytes].
  std::uint64_t max_chunk_bytes = std::uint64_t{1} << 30;
};

// A file that cannot be opened or is not a well-formed MCAP file.
class McapError : public std::runtime_error {
 public:
  // 'offset' is the file offset of the problem (for a record in a chunk:
  // of the chunk record); the message reads "PATH: at byte OFFSET: WHAT".
  McapError(const std::string& path, std::uint64_t offset, const std::string& what);
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

// One message. 'channel' and 'schema' point into the reader and stay valid
// as long as it lives; 'schema' is null for a channel without schema (id 0).
struct McapMessage {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;       // [ns]
  std::uint64_t publish_time = 0;   // [ns]
  std::vector<std::uint8_t> data;   // the message bytes (CDR with its header for ROS 2)
  std::uint64_t record_offset = 0;  // of the Message record, or of the Chunk that holds it
};

// How the data section ended, once Next() has returned false.
enum class McapEnd {
  kNotYet,     // Next() has not returned false yet
  kDataEnd,    // a Data End record (or a Footer) closed the data section
  kTruncated,  // the file ends inside a record, or with no Data End
  kError,      // Next() threw a McapError
};

class McapReader {
 public:
  // Opens 'path' and reads the magic and the Header. Throws McapError.
  explicit McapReader(const std::string& path, const McapReaderOptions& options = {});
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  // The next message; false at the end of the data section (see end()).
  // Throws McapError on a malformed file; after that the reader is at end.
  bool Next(McapMessage& message);

  // Starts over at the first record after the Header (for looping). The
  // schemas and channels seen so far stay.
  void Rewind();

  McapEnd end() const { return end_; }
  // For kTruncated: where the file ends and in what, for a log line.
  const std::string& end_detail() const { return end_detail_; }

  const std::string& path() const { return path_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  std::uint64_t file_size() const { return file_size_; }
  // File offset of the next record to read: position() / file_size() is
  // the progress.
  std::uint64_t position() const { return position_; }
  // Channels and schemas by id, as far as the file has been read.
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }

 private:
  void Open();
  [[noreturn]] void Fail(std::uint64_t offset, const std::string& what);
  void ReadExact(std::uint8_t* out, std::uint64_t size);
  void Seek(std::uint64_t offset);
  void Truncated(std::uint64_t record_offset, const std::string& what);
  // Parses one Schema/Channel/Message record's content; true for a message.
  bool TakeRecord(std::uint8_t opcode, const std::uint8_t* content, std::uint64_t length,
                  std::uint64_t offset, McapMessage& message);
  void LoadChunk(std::uint64_t offset, std::uint64_t length);
  bool NextInChunk(McapMessage& message);

  std::string path_;
  McapReaderOptions options_;
  std::FILE* file_ = nullptr;
  std::uint64_t file_size_ = 0;
  std::uint64_t first_record_ = 0;
  std::uint64_t position_ = 0;
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  McapEnd end_ = McapEnd::kNotYet;
  std::string end_detail_;
  // The chunk being read: its decompressed records and the next one's index.
  std::vector<std::uint8_t> chunk_;
  std::vector<std::uint8_t> compressed_;
  std::uint64_t chunk_at_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool in_chunk_ = false;
  std::vector<std::uint8_t> record_;
};

}  // namespace xhmap::mcap

#endif  // XHMAP_MCAP_MCAP_READER_H_
