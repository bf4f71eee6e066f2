#include "services/common/mcap/mcap_records.h"

#include <cstring>

namespace xhmap::mcap {
namespace {

void PutLittle(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}
void U8(std::vector<std::uint8_t>& out, std::uint8_t v) { out.push_back(v); }
void U16(std::vector<std::uint8_t>& out, std::uint16_t v) { PutLittle(out, v, 2); }
void U32(std::vector<std::uint8_t>& out, std::uint32_t v) { PutLittle(out, v, 4); }
void U64(std::vector<std::uint8_t>& out, std::uint64_t v) { PutLittle(out, v, 8); }

void Bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t size) {
  if (size == 0) return;
  const std::size_t at = out.size();
  out.resize(at + size);
  std::memcpy(out.data() + at, data, size);
}

void String(std::vector<std::uint8_t>& out, const std::string& s) {
  U32(out, static_cast<std::uint32_t>(s.size()));
  Bytes(out, s.data(), s.size());
}

// Patches a u32 byte length written as 0 at 'at' to cover what followed it.
void PatchLength32(std::vector<std::uint8_t>& out, std::size_t at) {
  const auto length = static_cast<std::uint32_t>(out.size() - at - 4);
  for (int i = 0; i < 4; ++i) out[at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void IdToU64Map(std::vector<std::uint8_t>& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  const std::size_t at = out.size();
  U32(out, 0);
  for (const auto& [key, value] : m) {
    U16(out, key);
    U64(out, value);
  }
  PatchLength32(out, at);
}

// Writes a record's opcode and a placeholder length; EndRecord patches it.
std::size_t BeginRecord(std::vector<std::uint8_t>& out, Opcode opcode) {
  const std::size_t at = out.size();
  U8(out, static_cast<std::uint8_t>(opcode));
  U64(out, 0);
  return at;
}

void EndRecord(std::vector<std::uint8_t>& out, std::size_t at) {
  const std::uint64_t length = out.size() - at - kRecordPrefixBytes;
  for (int i = 0; i < 8; ++i) out[at + 1 + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

}  // namespace

void AppendHeader(std::vector<std::uint8_t>& out, const std::string& profile,
                  const std::string& library) {
  const std::size_t at = BeginRecord(out, Opcode::kHeader);
  String(out, profile);
  String(out, library);
  EndRecord(out, at);
}

void AppendSchema(std::vector<std::uint8_t>& out, const Schema& schema) {
  const std::size_t at = BeginRecord(out, Opcode::kSchema);
  U16(out, schema.id);
  String(out, schema.name);
  String(out, schema.encoding);
  String(out, schema.data);  // u32-prefixed bytes, laid out as a string
  EndRecord(out, at);
}

void AppendChannel(std::vector<std::uint8_t>& out, const Channel& channel) {
  const std::size_t at = BeginRecord(out, Opcode::kChannel);
  U16(out, channel.id);
  U16(out, channel.schema_id);
  String(out, channel.topic);
  String(out, channel.message_encoding);
  const std::size_t map_at = out.size();
  U32(out, 0);
  for (const auto& [key, value] : channel.metadata) {
    String(out, key);
    String(out, value);
  }
  PatchLength32(out, map_at);
  EndRecord(out, at);
}

void AppendMessage(std::vector<std::uint8_t>& out, std::uint16_t channel_id, std::uint32_t sequence,
                   std::uint64_t log_time, std::uint64_t publish_time, const std::uint8_t* data,
                   std::size_t size) {
  out.reserve(out.size() + kRecordPrefixBytes + kMessageFieldsBytes + size);
  const std::size_t at = BeginRecord(out, Opcode::kMessage);
  U16(out, channel_id);
  U32(out, sequence);
  U64(out, log_time);
  U64(out, publish_time);
  Bytes(out, data, size);
  EndRecord(out, at);
}

void AppendMessageIndex(std::vector<std::uint8_t>& out, std::uint16_t channel_id,
                        const std::vector<MessageIndexEntry>& entries) {
  const std::size_t at = BeginRecord(out, Opcode::kMessageIndex);
  U16(out, channel_id);
  U32(out, static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [log_time, offset] : entries) {
    U64(out, log_time);
    U64(out, offset);
  }
  EndRecord(out, at);
}

void AppendChunkHead(std::vector<std::uint8_t>& out, std::uint64_t message_start_time,
                     std::uint64_t message_end_time, std::uint64_t uncompressed_size,
                     std::uint32_t uncompressed_crc, const std::string& compression,
                     std::uint64_t records_size) {
  const std::size_t at = BeginRecord(out, Opcode::kChunk);
  U64(out, message_start_time);
  U64(out, message_end_time);
  U64(out, uncompressed_size);
  U32(out, uncompressed_crc);
  String(out, compression);
  U64(out, records_size);
  EndRecord(out, at);
  // The content length counts the records that follow.
  const std::uint64_t length = out.size() - at - kRecordPrefixBytes + records_size;
  for (int i = 0; i < 8; ++i) out[at + 1 + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void AppendChunkIndex(std::vector<std::uint8_t>& out, const ChunkIndex& index) {
  const std::size_t at = BeginRecord(out, Opcode::kChunkIndex);
  U64(out, index.message_start_time);
  U64(out, index.message_end_time);
  U64(out, index.chunk_start_offset);
  U64(out, index.chunk_length);
  IdToU64Map(out, index.message_index_offsets);
  U64(out, index.message_index_length);
  String(out, index.compression);
  U64(out, index.compressed_size);
  U64(out, index.uncompressed_size);
  EndRecord(out, at);
}

void AppendStatistics(std::vector<std::uint8_t>& out, const Statistics& s) {
  const std::size_t at = BeginRecord(out, Opcode::kStatistics);
  U64(out, s.message_count);
  U16(out, s.schema_count);
  U32(out, s.channel_count);
  U32(out, 0);  // attachments
  U32(out, 0);  // metadata records
  U32(out, s.chunk_count);
  U64(out, s.message_start_time);
  U64(out, s.message_end_time);
  IdToU64Map(out, s.channel_message_counts);
  EndRecord(out, at);
}

void AppendDataEnd(std::vector<std::uint8_t>& out, std::uint32_t data_section_crc) {
  const std::size_t at = BeginRecord(out, Opcode::kDataEnd);
  U32(out, data_section_crc);
  EndRecord(out, at);
}

void AppendSummaryOffset(std::vector<std::uint8_t>& out, Opcode group_opcode,
                         std::uint64_t group_start, std::uint64_t group_length) {
  const std::size_t at = BeginRecord(out, Opcode::kSummaryOffset);
  U8(out, static_cast<std::uint8_t>(group_opcode));
  U64(out, group_start);
  U64(out, group_length);
  EndRecord(out, at);
}

void AppendFooter(std::vector<std::uint8_t>& out, std::uint64_t summary_start,
                  std::uint64_t summary_offset_start, std::uint32_t summary_crc) {
  const std::size_t at = BeginRecord(out, Opcode::kFooter);
  U64(out, summary_start);
  U64(out, summary_offset_start);
  U32(out, summary_crc);
  EndRecord(out, at);
}

}  // namespace xhmap::mcap
