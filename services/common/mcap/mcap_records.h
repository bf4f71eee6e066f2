#ifndef XHMAP_RECORD_MCAP_RECORDS_H_
#define XHMAP_RECORD_MCAP_RECORDS_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

// The records of the MCAP container format (version 0), serialized as the
// specification lays them out: <opcode u8><content length u64><content>,
// integers little-endian, strings and maps with a u32 byte length first,
// timestamps as u64 nanoseconds.
namespace xhmap::mcap {

// Begins and ends every MCAP file.
inline constexpr std::array<std::uint8_t, 8> kMcapMagic = {0x89, 'M', 'C',  'A',
                                                           'P',  '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Opcode and content length: what precedes every record's content [bytes].
inline constexpr std::size_t kRecordPrefixBytes = 9;
// The fields of a Message record before its data [bytes].
inline constexpr std::size_t kMessageFieldsBytes = 2 + 4 + 8 + 8;

struct Schema {
  std::uint16_t id = 0;  // 0 is invalid
  std::string name;      // e.g. "nav_msgs/msg/OccupancyGrid"
  std::string encoding;  // e.g. "ros2msg"
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

// Where one chunk and its message indexes are in the file.
struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  // of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        // the whole record, prefix included
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  // channel -> record offset
  std::uint64_t message_index_length = 0;  // all message index records after the chunk
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

// (log time, offset of the Message record in the uncompressed chunk records).
using MessageIndexEntry = std::pair<std::uint64_t, std::uint64_t>;

// Each appends one whole record (opcode, length, content) to 'out'.
void AppendHeader(std::vector<std::uint8_t>& out, const std::string& profile,
                  const std::string& library);
void AppendSchema(std::vector<std::uint8_t>& out, const Schema& schema);
void AppendChannel(std::vector<std::uint8_t>& out, const Channel& channel);
void AppendMessage(std::vector<std::uint8_t>& out, std::uint16_t channel_id, std::uint32_t sequence,
                   std::uint64_t log_time, std::uint64_t publish_time, const std::uint8_t* data,
                   std::size_t size);
void AppendMessageIndex(std::vector<std::uint8_t>& out, std::uint16_t channel_id,
                        const std::vector<MessageIndexEntry>& entries);
void AppendChunkIndex(std::vector<std::uint8_t>& out, const ChunkIndex& index);
void AppendStatistics(std::vector<std::uint8_t>& out, const Statistics& statistics);
void AppendDataEnd(std::vector<std::uint8_t>& out, std::uint32_t data_section_crc);
void AppendSummaryOffset(std::vector<std::uint8_t>& out, Opcode group_opcode,
                         std::uint64_t group_start, std::uint64_t group_length);
void AppendFooter(std::vector<std::uint8_t>& out, std::uint64_t summary_start,
                  std::uint64_t summary_offset_start, std::uint32_t summary_crc);

// A Chunk record without its records field's bytes, which follow it in the
// file ('records_size' of them, compressed as 'compression' says): the
// writer streams those from the compression buffer.
void AppendChunkHead(std::vector<std::uint8_t>& out, std::uint64_t message_start_time,
                     std::uint64_t message_end_time, std::uint64_t uncompressed_size,
                     std::uint32_t uncompressed_crc, const std::string& compression,
                     std::uint64_t records_size);

// The footer's content length: summary start, summary offset start, CRC.
inline constexpr std::size_t kFooterContentBytes = 8 + 8 + 4;

}  // namespace xhmap::mcap

#endif  // XHMAP_RECORD_MCAP_RECORDS_H_
