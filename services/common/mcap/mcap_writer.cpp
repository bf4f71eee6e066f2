#include "services/common/mcap/mcap_writer.h"

#include <algorithm>

namespace xhmap::mcap {

McapWriter::McapWriter(const std::string& path, const McapWriterOptions& options)
    : options_(options), file_(path) {
  std::vector<std::uint8_t> head(kMcapMagic.begin(), kMcapMagic.end());
  AppendHeader(head, options_.profile, options_.library);
  Emit(head.data(), head.size());
}

McapWriter::~McapWriter() {
  try {
    Close();
  } catch (...) {
    // Destructors must not throw; Close() reports errors to those who call it.
  }
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  Schema schema{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  AppendSchema(records_, schema);
  schemas_.push_back(std::move(schema));
  statistics_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  Channel channel{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic,
                  message_encoding, metadata};
  AppendChannel(records_, channel);
  channels_.push_back(std::move(channel));
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void McapWriter::Write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                       std::uint64_t publish_time, const std::uint8_t* data, std::size_t size) {
  if (closed_) throw OutputError("'" + file_.path() + "' is closed");
  message_indexes_[channel_id].emplace_back(log_time, records_.size());
  AppendMessage(records_, channel_id, sequence, log_time, publish_time, data, size);
  chunk_start_time_ = chunk_has_messages_ ? std::min(chunk_start_time_, log_time) : log_time;
  chunk_end_time_ = chunk_has_messages_ ? std::max(chunk_end_time_, log_time) : log_time;
  chunk_has_messages_ = true;
  Statistics& s = statistics_;
  s.message_start_time = s.message_count > 0 ? std::min(s.message_start_time, log_time) : log_time;
  s.message_end_time = s.message_count > 0 ? std::max(s.message_end_time, log_time) : log_time;
  ++s.message_count;
  ++s.channel_message_counts[channel_id];
  if (records_.size() >= options_.chunk_size) FlushChunk();
}

void McapWriter::FlushChunk() {
  if (records_.empty()) return;
  const std::uint32_t crc = Crc32Of(records_.data(), records_.size());
  const bool compressed = options_.compression != Compression::kNone;
  if (compressed) Compress(options_.compression, records_.data(), records_.size(), compressed_);
  const std::vector<std::uint8_t>& body = compressed ? compressed_ : records_;

  ChunkIndex index;
  index.message_start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  index.message_end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  index.chunk_start_offset = file_.size();
  index.compression = CompressionField(options_.compression);
  index.compressed_size = body.size();
  index.uncompressed_size = records_.size();

  scratch_.clear();
  AppendChunkHead(scratch_, index.message_start_time, index.message_end_time, records_.size(), crc,
                  index.compression, body.size());
  index.chunk_length = scratch_.size() + body.size();
  Emit(scratch_.data(), scratch_.size());
  Emit(body.data(), body.size());

  scratch_.clear();
  const std::uint64_t indexes_start = file_.size();
  for (const auto& [channel_id, entries] : message_indexes_) {
    index.message_index_offsets[channel_id] = indexes_start + scratch_.size();
    AppendMessageIndex(scratch_, channel_id, entries);
  }
  index.message_index_length = scratch_.size();
  Emit(scratch_.data(), scratch_.size());

  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  // A very large message grew the buffers: give that memory back.
  const std::size_t keep = options_.chunk_size + (1u << 20);
  records_.clear();
  if (records_.capacity() > 2 * keep) records_.shrink_to_fit();
  if (compressed_.capacity() > 2 * keep) compressed_ = std::vector<std::uint8_t>();
  message_indexes_.clear();
  chunk_has_messages_ = false;
}

void McapWriter::Close() {
  if (closed_) return;
  closed_ = true;
  FlushChunk();
  std::vector<std::uint8_t> out;
  AppendDataEnd(out, data_crc_.value());
  const std::uint64_t summary_start = file_.size() + out.size();
  const std::size_t summary_at = out.size();

  struct Group {
    Opcode opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  const auto group = [&](Opcode opcode, const auto& append_all) {
    const std::size_t at = out.size();
    append_all();
    if (out.size() > at)
      groups.push_back({opcode, summary_start + (at - summary_at), out.size() - at});
  };
  group(Opcode::kSchema, [&] {
    for (const Schema& s : schemas_) AppendSchema(out, s);
  });
  group(Opcode::kChannel, [&] {
    for (const Channel& c : channels_) AppendChannel(out, c);
  });
  group(Opcode::kStatistics, [&] { AppendStatistics(out, statistics_); });
  group(Opcode::kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) AppendChunkIndex(out, c);
  });
  const std::uint64_t summary_offset_start = summary_start + (out.size() - summary_at);
  for (const Group& g : groups) AppendSummaryOffset(out, g.opcode, g.start, g.length);
  AppendFooter(out, summary_start, summary_offset_start, 0);
  // The summary CRC covers the summary up to the footer's CRC field.
  const std::uint32_t summary_crc = Crc32Of(out.data() + summary_at, out.size() - summary_at - 4);
  for (int i = 0; i < 4; ++i)
    out[out.size() - 4 + i] = static_cast<std::uint8_t>(summary_crc >> (8 * i));
  out.insert(out.end(), kMcapMagic.begin(), kMcapMagic.end());
  Emit(out.data(), out.size());
  file_.Close();
}

void McapWriter::Emit(const std::uint8_t* data, std::size_t size) {
  data_crc_.Update(data, size);
  file_.Write(data, size);
}

}  // namespace xhmap::mcap
