#include "services/common/mcap/mcap_reader.h"

#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <functional>

#include "services/common/mcap/chunk_compression.h"
#include "services/common/mcap/crc32.h"

namespace xhmap::mcap {
namespace {

// The fixed fields of a Chunk record before its compression string:
// start and end time, uncompressed size, uncompressed CRC, string length.
constexpr std::uint64_t kChunkFixedBytes = 8 + 8 + 8 + 4 + 4;

std::string Hex(std::uint8_t opcode) {
  static const char* const kDigits = "0123456789abcdef";
  return std::string("0x") + kDigits[opcode >> 4] + kDigits[opcode & 15];
}

// Little-endian fields of one record's content; every read is bounded by
// the content and a short one is reported through 'fail'.
class Fields {
 public:
  template <typename Fail>
  Fields(const std::uint8_t* data, std::uint64_t size, const char* record, Fail&& fail)
      : data_(data), size_(size) {
    fail_ = [record, &fail](const std::string& what) {
      fail(std::string(record) + " record: " + what);
    };
  }
  std::uint64_t Int(int bytes) {
    Need(static_cast<std::uint64_t>(bytes), "a field runs past the record's end");
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(data_[at_++]) << (8 * i);
    return v;
  }
  std::string String() {
    const std::uint64_t n = Int(4);
    Need(n, "a string of " + std::to_string(n) + " bytes runs past the record's end");
    std::string s(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n;
    return s;
  }
  std::uint64_t left() const { return size_ - at_; }
  const std::uint8_t* here() const { return data_ + at_; }

 private:
  void Need(std::uint64_t n, const std::string& what) {
    if (n > size_ - at_) fail_(what);
  }
  const std::uint8_t* data_;
  std::uint64_t size_;
  std::uint64_t at_ = 0;
  std::function<void(const std::string&)> fail_;
};

}  // namespace

McapError::McapError(const std::string& path, std::uint64_t offset, const std::string& what)
    : std::runtime_error(path + ": at byte " + std::to_string(offset) + ": " + what),
      offset_(offset) {}

McapReader::McapReader(const std::string& path, const McapReaderOptions& options)
    : path_(path), options_(options) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) Fail(0, std::string("cannot open: ") + std::strerror(errno));
  try {
    Open();
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

void McapReader::Open() {
  struct stat info {};
  if (fstat(fileno(file_), &info) != 0 || !S_ISREG(info.st_mode)) Fail(0, "not a regular file");
  file_size_ = static_cast<std::uint64_t>(info.st_size);
  std::array<std::uint8_t, kMcapMagic.size()> magic{};
  if (file_size_ < magic.size() ||
      std::fread(magic.data(), 1, magic.size(), file_) != magic.size() || magic != kMcapMagic) {
    Fail(0, "not an MCAP file (no MCAP magic at its start)");
  }
  position_ = magic.size();
  first_record_ = position_;
  std::array<std::uint8_t, kRecordPrefixBytes> prefix{};
  if (file_size_ - position_ < prefix.size()) {
    Truncated(position_, "the file ends before its Header record");
    return;
  }
  ReadExact(prefix.data(), prefix.size());
  std::uint64_t length = 0;
  for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(prefix[1 + i]) << (8 * i);
  if (prefix[0] != static_cast<std::uint8_t>(Opcode::kHeader)) {
    Fail(position_, "the first record is opcode " + Hex(prefix[0]) + ", not a Header (0x01)");
  }
  if (length > file_size_ - position_ - prefix.size()) {
    Truncated(position_, "the file ends inside its Header record");
    return;
  }
  if (length > options_.max_chunk_bytes) Fail(position_, "Header record too long");
  record_.resize(length);
  ReadExact(record_.data(), length);
  const std::uint64_t at = position_;
  Fields fields(record_.data(), length, "Header", [&](const std::string& w) { Fail(at, w); });
  profile_ = fields.String();
  library_ = fields.String();
  position_ += prefix.size() + length;
  first_record_ = position_;
}

McapReader::~McapReader() {
  if (file_ != nullptr) std::fclose(file_);
}

void McapReader::Fail(std::uint64_t offset, const std::string& what) {
  end_ = McapEnd::kError;
  throw McapError(path_, offset, what);
}

void McapReader::Truncated(std::uint64_t record_offset, const std::string& what) {
  end_ = McapEnd::kTruncated;
  end_detail_ = path_ + ": truncated at byte " + std::to_string(file_size_) + " (record at byte " +
                std::to_string(record_offset) + "): " + what;
}

void McapReader::Seek(std::uint64_t offset) {
  if (fseeko(file_, static_cast<off_t>(offset), SEEK_SET) != 0) {
    Fail(offset, std::string("cannot seek: ") + std::strerror(errno));
  }
}

void McapReader::ReadExact(std::uint8_t* out, std::uint64_t size) {
  if (size == 0) return;
  if (std::fread(out, 1, size, file_) != size) {
    // The size was checked against the file's: it shrank, or a read error.
    Fail(position_,
         "read failed" + std::string(std::ferror(file_) ? ": I/O error" : ": short read"));
  }
}

void McapReader::Rewind() {
  position_ = first_record_;
  in_chunk_ = false;
  chunk_.clear();
  end_ = McapEnd::kNotYet;
  end_detail_.clear();
}

bool McapReader::Next(McapMessage& message) {
  while (end_ == McapEnd::kNotYet) {
    if (in_chunk_) {
      if (NextInChunk(message)) return true;
      in_chunk_ = false;
      continue;
    }
    const std::uint64_t offset = position_;
    const std::uint64_t left = file_size_ - offset;
    if (left < kRecordPrefixBytes) {
      Truncated(offset, left == 0 ? "the file ends with no Data End record"
                                  : "the file ends inside a record's opcode and length");
      return false;
    }
    Seek(offset);
    std::array<std::uint8_t, kRecordPrefixBytes> prefix{};
    ReadExact(prefix.data(), prefix.size());
    const std::uint8_t opcode = prefix[0];
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(prefix[1 + i]) << (8 * i);
    if (length > left - kRecordPrefixBytes) {
      Truncated(offset, "record " + Hex(opcode) + " of " + std::to_string(length) +
                            " bytes runs past the end of the file");
      return false;
    }
    position_ = offset + kRecordPrefixBytes + length;
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kDataEnd:
      case Opcode::kFooter:
        end_ = McapEnd::kDataEnd;
        return false;
      case Opcode::kHeader:
        Fail(offset, "a second Header record");
      case Opcode::kChunk:
        LoadChunk(offset, length);
        continue;
      case Opcode::kSchema:
      case Opcode::kChannel:
      case Opcode::kMessage:
        if (length > options_.max_chunk_bytes) {
          Fail(offset, "record of " + std::to_string(length) + " bytes is longer than the limit " +
                           std::to_string(options_.max_chunk_bytes));
        }
        record_.resize(length);
        ReadExact(record_.data(), length);
        if (TakeRecord(opcode, record_.data(), length, offset, message)) return true;
        continue;
      default:
        continue;  // skipped by its length, as the specification asks
    }
  }
  return false;
}

void McapReader::LoadChunk(std::uint64_t offset, std::uint64_t length) {
  const auto fail = [&](const std::string& what) { Fail(offset, "Chunk record: " + what); };
  // The fixed fields, the compression name's length and the records' size.
  if (length < kChunkFixedBytes + 8) fail("shorter than its fixed fields");
  std::array<std::uint8_t, kChunkFixedBytes> head{};
  ReadExact(head.data(), head.size());
  Fields fixed(head.data(), head.size(), "Chunk", fail);
  fixed.Int(8);  // message start time
  fixed.Int(8);  // message end time
  const std::uint64_t uncompressed_size = fixed.Int(8);
  const auto crc = static_cast<std::uint32_t>(fixed.Int(4));
  const std::uint64_t compression_length = fixed.Int(4);
  if (compression_length > length - kChunkFixedBytes - 8) fail("compression name runs past it");
  std::string compression(compression_length, '\0');
  ReadExact(reinterpret_cast<std::uint8_t*>(compression.data()), compression_length);
  std::array<std::uint8_t, 8> size_field{};
  ReadExact(size_field.data(), size_field.size());
  std::uint64_t records_size = 0;
  for (int i = 0; i < 8; ++i) records_size |= static_cast<std::uint64_t>(size_field[i]) << (8 * i);
  if (records_size > length - kChunkFixedBytes - compression_length - 8) {
    fail("records of " + std::to_string(records_size) + " bytes run past the record's end");
  }
  if (uncompressed_size > options_.max_chunk_bytes || records_size > options_.max_chunk_bytes) {
    fail("chunk of " + std::to_string(std::max(uncompressed_size, records_size)) +
         " bytes is larger than the limit " + std::to_string(options_.max_chunk_bytes));
  }
  Compression kind = Compression::kNone;
  if (compression == "lz4") {
    kind = Compression::kLz4;
  } else if (compression == "zstd") {
    kind = Compression::kZstd;
  } else if (!compression.empty()) {
    fail("unsupported compression '" + compression + "'");
  }
  compressed_.resize(records_size);
  ReadExact(compressed_.data(), records_size);
  try {
    Decompress(kind, compressed_.data(), records_size, uncompressed_size, chunk_);
  } catch (const CompressionError& e) {
    fail(std::string("records do not decompress to the stated ") +
         std::to_string(uncompressed_size) + " bytes: " + e.what());
  }
  if (crc != 0 && Crc32Of(chunk_.data(), chunk_.size()) != crc) {
    fail("CRC of the uncompressed records does not match");
  }
  // Give back the memory of an unusually large chunk.
  if (compressed_.capacity() > (std::uint64_t{64} << 20)) compressed_ = {};
  chunk_at_ = 0;
  chunk_offset_ = offset;
  in_chunk_ = true;
}

bool McapReader::NextInChunk(McapMessage& message) {
  while (chunk_at_ < chunk_.size()) {
    const std::uint64_t left = chunk_.size() - chunk_at_;
    if (left < kRecordPrefixBytes) Fail(chunk_offset_, "Chunk record: a record is cut off in it");
    const std::uint8_t* prefix = chunk_.data() + chunk_at_;
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(prefix[1 + i]) << (8 * i);
    if (length > left - kRecordPrefixBytes) {
      Fail(chunk_offset_, "Chunk record: record " + Hex(prefix[0]) + " of " +
                              std::to_string(length) + " bytes runs past the chunk's end");
    }
    chunk_at_ += kRecordPrefixBytes + length;
    if (TakeRecord(prefix[0], prefix + kRecordPrefixBytes, length, chunk_offset_, message)) {
      return true;
    }
  }
  return false;
}

bool McapReader::TakeRecord(std::uint8_t opcode, const std::uint8_t* content, std::uint64_t length,
                            std::uint64_t offset, McapMessage& message) {
  const auto fail = [&](const std::string& what) { Fail(offset, what); };
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::kSchema: {
      Fields f(content, length, "Schema", fail);
      Schema schema;
      schema.id = static_cast<std::uint16_t>(f.Int(2));
      schema.name = f.String();
      schema.encoding = f.String();
      schema.data = f.String();
      if (schema.id == 0) fail("Schema record: id 0 is reserved for 'no schema'");
      schemas_.emplace(schema.id, std::move(schema));
      return false;
    }
    case Opcode::kChannel: {
      Fields f(content, length, "Channel", fail);
      Channel channel;
      channel.id = static_cast<std::uint16_t>(f.Int(2));
      channel.schema_id = static_cast<std::uint16_t>(f.Int(2));
      channel.topic = f.String();
      channel.message_encoding = f.String();
      const std::uint64_t map_bytes = f.Int(4);
      if (map_bytes > f.left()) fail("Channel record: metadata runs past the record's end");
      Fields map(f.here(), map_bytes, "Channel metadata", fail);
      while (map.left() > 0) {
        std::string key = map.String();
        channel.metadata[key] = map.String();
      }
      if (channel.schema_id != 0 && schemas_.count(channel.schema_id) == 0) {
        fail("Channel record: channel " + std::to_string(channel.id) + " ('" + channel.topic +
             "') names schema " + std::to_string(channel.schema_id) + ", not defined before it");
      }
      channels_.emplace(channel.id, std::move(channel));
      return false;
    }
    case Opcode::kMessage: {
      Fields f(content, length, "Message", fail);
      const auto channel_id = static_cast<std::uint16_t>(f.Int(2));
      const auto channel = channels_.find(channel_id);
      if (channel == channels_.end()) {
        fail("Message record: channel " + std::to_string(channel_id) + " is not defined before it");
      }
      message.channel = &channel->second;
      const auto schema = schemas_.find(channel->second.schema_id);
      message.schema = schema == schemas_.end() ? nullptr : &schema->second;
      message.sequence = static_cast<std::uint32_t>(f.Int(4));
      message.log_time = f.Int(8);
      message.publish_time = f.Int(8);
      message.data.assign(f.here(), f.here() + f.left());
      message.record_offset = offset;
      return true;
    }
    default:
      return false;
  }
}

}  // namespace xhmap::mcap
