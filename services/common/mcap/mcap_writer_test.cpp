#include "services/common/mcap/mcap_writer.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/mcap/chunk_compression.h"
#include "services/common/mcap/crc32.h"
#include "services/common/mcap/mcap_records.h"

namespace xhmap::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Reads little-endian fields from a byte range, failing the test on overrun.
class Cursor {
 public:
  Cursor(const Bytes& bytes, std::size_t at, std::size_t end) : b_(bytes), at_(at), end_(end) {}
  std::uint64_t Int(int n) {
    EXPECT_LE(at_ + n, end_);
    std::uint64_t v = 0;
    for (int i = 0; i < n && at_ < end_; ++i) v |= static_cast<std::uint64_t>(b_[at_++]) << (8 * i);
    return v;
  }
  std::string Str() {
    const std::size_t n = Int(4);
    EXPECT_LE(at_ + n, end_);
    std::string s(b_.begin() + at_, b_.begin() + at_ + n);
    at_ += n;
    return s;
  }
  std::size_t at() const { return at_; }
  void Skip(std::size_t n) { at_ += n; }
  bool done() const { return at_ >= end_; }

 private:
  const Bytes& b_;
  std::size_t at_, end_;
};

struct Record {
  std::uint8_t opcode;
  std::size_t start;    // of the opcode
  std::size_t content;  // of the content
  std::uint64_t length;
};

// The records of bytes [at, end).
std::vector<Record> Records(const Bytes& b, std::size_t at, std::size_t end) {
  std::vector<Record> out;
  while (at < end) {
    Cursor c(b, at + 1, end);
    const std::uint64_t length = c.Int(8);
    out.push_back({b[at], at, at + kRecordPrefixBytes, length});
    at += kRecordPrefixBytes + length;
  }
  EXPECT_EQ(at, end) << "records overrun their section";
  return out;
}

Bytes ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

class McapWriterTest : public ::testing::Test {
 protected:
  void TearDown() override { std::remove(path_.c_str()); }
  std::string path_ =
      ::testing::TempDir() + "mcap_writer_test_" + std::to_string(::getpid()) + ".mcap";
};

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(Crc32Of(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), 0xCBF43926u);
  Crc32 parts;
  parts.Update(reinterpret_cast<const std::uint8_t*>(text.data()), 4);
  parts.Update(reinterpret_cast<const std::uint8_t*>(text.data()) + 4, 5);
  EXPECT_EQ(parts.value(), 0xCBF43926u);
  EXPECT_EQ(Crc32Of(nullptr, 0), 0u);
}

TEST(McapRecordsTest, LaysOutAMessageAsTheSpecificationSays) {
  Bytes out;
  const std::uint8_t data[] = {0xAA, 0xBB};
  AppendMessage(out, 0x0102, 0x03040506, 0x1122334455667788ull, 9, data, 2);
  const Bytes expected = {0x05, 24,   0,    0,    0,    0,    0,    0,    0,  // opcode, length
                          0x02, 0x01, 0x06, 0x05, 0x04, 0x03,                 // channel, sequence
                          0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11,     // log time
                          9,    0,    0,    0,    0,    0,    0,    0,        // publish time
                          0xAA, 0xBB};
  EXPECT_EQ(out, expected);
}

TEST(McapRecordsTest, LaysOutAChannelWithItsMetadataMap) {
  Bytes out;
  AppendChannel(out, Channel{3, 1, "/a", "cdr", {{"k", "v"}}});
  const Bytes expected = {0x04, 31, 0, 0, 0,   0,   0,   0, 0,   3, 0, 1, 0,  // opcode, length, ids
                          2,    0,  0, 0, '/', 'a',                           // topic
                          3,    0,  0, 0, 'c', 'd', 'r',                      // encoding
                          10,   0,  0, 0, 1,   0,   0,   0, 'k', 1, 0, 0, 0, 'v'};
  EXPECT_EQ(out, expected);
}

// Writes 'count' messages of 'size' bytes on two channels, then reads the
// file back and checks every structure the specification asks for.
void WriteAndCheck(const std::string& path, Compression compression, std::size_t chunk_size,
                   int count, std::size_t size, std::uint32_t expected_chunks) {
  {
    McapWriterOptions options;
    options.compression = compression;
    options.chunk_size = chunk_size;
    McapWriter w(path, options);
    const std::uint16_t schema = w.AddSchema("pkg/msg/T", "ros2msg", "int32 a\n");
    const std::uint16_t a = w.AddChannel(schema, "/a", "cdr");
    const std::uint16_t b = w.AddChannel(schema, "/b", "cdr", {{"offered_qos_profiles", ""}});
    for (int i = 0; i < count; ++i) {
      const Bytes data(size, static_cast<std::uint8_t>(i));
      w.Write(i % 3 == 0 ? b : a, 0, 1000 + i, 500 + i, data.data(), data.size());
    }
    w.Close();
    EXPECT_EQ(w.chunk_count(), expected_chunks);
  }
  const Bytes f = ReadFile(path);
  ASSERT_GT(f.size(), 2 * kMcapMagic.size());
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), f.begin()));
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), f.end() - kMcapMagic.size()));

  const std::size_t footer_at =
      f.size() - kMcapMagic.size() - kRecordPrefixBytes - kFooterContentBytes;
  ASSERT_EQ(f[footer_at], static_cast<std::uint8_t>(Opcode::kFooter));
  Cursor footer(f, footer_at + kRecordPrefixBytes,
                footer_at + kRecordPrefixBytes + kFooterContentBytes);
  const std::size_t summary_start = footer.Int(8), summary_offset_start = footer.Int(8);
  const std::uint32_t summary_crc = static_cast<std::uint32_t>(footer.Int(4));
  EXPECT_EQ(summary_crc,
            Crc32Of(f.data() + summary_start, footer_at + kRecordPrefixBytes + 16 - summary_start));

  // Data section: header, chunks each followed by their message indexes, data end.
  const auto data = Records(f, kMcapMagic.size(), summary_start);
  ASSERT_GE(data.size(), 2u);
  EXPECT_EQ(data.front().opcode, static_cast<std::uint8_t>(Opcode::kHeader));
  Cursor header(f, data.front().content, data.front().content + data.front().length);
  EXPECT_EQ(header.Str(), "ros2");
  EXPECT_EQ(header.Str(), "xhmap-record");
  const Record& end = data.back();
  EXPECT_EQ(end.opcode, static_cast<std::uint8_t>(Opcode::kDataEnd));
  EXPECT_EQ(Cursor(f, end.content, end.content + 4).Int(4), Crc32Of(f.data(), end.start));

  std::vector<std::size_t> chunk_starts;
  std::uint64_t messages = 0;
  for (std::size_t i = 1; i + 1 < data.size(); ++i) {
    const Record& r = data[i];
    if (r.opcode == static_cast<std::uint8_t>(Opcode::kMessageIndex)) {
      EXPECT_FALSE(chunk_starts.empty()) << "message index before any chunk";
      continue;
    }
    ASSERT_EQ(r.opcode, static_cast<std::uint8_t>(Opcode::kChunk)) << "record " << i;
    chunk_starts.push_back(r.start);
    Cursor c(f, r.content, r.content + r.length);
    const std::uint64_t start_time = c.Int(8), end_time = c.Int(8), uncompressed = c.Int(8);
    const std::uint32_t crc = static_cast<std::uint32_t>(c.Int(4));
    EXPECT_EQ(c.Str(), CompressionField(compression));
    const std::size_t records_size = c.Int(8);
    EXPECT_EQ(c.at() + records_size, r.content + r.length);
    Bytes plain;
    Decompress(compression, f.data() + c.at(), records_size, uncompressed, plain);
    EXPECT_EQ(Crc32Of(plain.data(), plain.size()), crc);
    // The message indexes right after the chunk point at its messages.
    std::uint64_t indexed = 0;
    for (std::size_t j = i + 1; data[j].opcode == static_cast<std::uint8_t>(Opcode::kMessageIndex);
         ++j) {
      Cursor m(f, data[j].content, data[j].content + data[j].length);
      const auto channel = m.Int(2);
      const std::size_t entries = m.Int(4) / 16;
      for (std::size_t e = 0; e < entries; ++e, ++indexed) {
        const std::uint64_t log_time = m.Int(8), offset = m.Int(8);
        ASSERT_LT(offset, plain.size());
        EXPECT_EQ(plain[offset], static_cast<std::uint8_t>(Opcode::kMessage));
        Cursor msg(plain, offset + kRecordPrefixBytes, plain.size());
        EXPECT_EQ(msg.Int(2), channel);
        msg.Int(4);
        EXPECT_EQ(msg.Int(8), log_time);
        EXPECT_GE(log_time, start_time);
        EXPECT_LE(log_time, end_time);
      }
    }
    messages += indexed;
  }
  EXPECT_EQ(messages, static_cast<std::uint64_t>(count));
  EXPECT_EQ(chunk_starts.size(), expected_chunks);

  // Summary: schema, channel, statistics and chunk index groups, each named
  // by a summary offset.
  const auto summary = Records(f, summary_start, summary_offset_start);
  std::vector<std::size_t> chunk_index_targets;
  for (const Record& r : summary) {
    Cursor c(f, r.content, r.content + r.length);
    if (r.opcode == static_cast<std::uint8_t>(Opcode::kStatistics)) {
      EXPECT_EQ(c.Int(8), static_cast<std::uint64_t>(count));
      EXPECT_EQ(c.Int(2), 1u);  // schemas
      EXPECT_EQ(c.Int(4), 2u);  // channels
      c.Int(4);
      c.Int(4);
      EXPECT_EQ(c.Int(4), expected_chunks);
      EXPECT_EQ(c.Int(8), count > 0 ? 1000u : 0u);
      EXPECT_EQ(c.Int(8), count > 0 ? 1000u + count - 1 : 0u);
    } else if (r.opcode == static_cast<std::uint8_t>(Opcode::kChunkIndex)) {
      c.Int(8);
      c.Int(8);
      const std::size_t chunk_at = c.Int(8), length = c.Int(8);
      EXPECT_EQ(f[chunk_at], static_cast<std::uint8_t>(Opcode::kChunk));
      Cursor prefix(f, chunk_at + 1, f.size());
      EXPECT_EQ(prefix.Int(8) + kRecordPrefixBytes, length);
      const std::size_t map_bytes = c.Int(4);
      for (std::size_t k = 0; k < map_bytes / 10; ++k) {
        c.Int(2);
        EXPECT_EQ(f[c.Int(8)], static_cast<std::uint8_t>(Opcode::kMessageIndex));
      }
      chunk_index_targets.push_back(chunk_at);
    }
  }
  EXPECT_EQ(chunk_index_targets, chunk_starts);
  const auto offsets = Records(f, summary_offset_start, footer_at);
  std::vector<std::uint8_t> groups;
  for (const Record& r : offsets) {
    ASSERT_EQ(r.opcode, static_cast<std::uint8_t>(Opcode::kSummaryOffset));
    Cursor c(f, r.content, r.content + r.length);
    groups.push_back(static_cast<std::uint8_t>(c.Int(1)));
    const std::size_t start = c.Int(8), length = c.Int(8);
    for (const Record& s : Records(f, start, start + length)) EXPECT_EQ(s.opcode, groups.back());
  }
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{0x03, 0x04, 0x0B, 0x08}));
}

TEST_F(McapWriterTest, WritesAValidIndexedFileUncompressed) {
  // Message records of 431 bytes: a 1000-byte chunk closes with its third.
  WriteAndCheck(path_, Compression::kNone, 1000, 10, 400, 4);
}

TEST_F(McapWriterTest, WritesAValidIndexedFileWithZstd) {
  WriteAndCheck(path_, Compression::kZstd, 1000, 10, 400, 4);
}

TEST_F(McapWriterTest, WritesAValidIndexedFileWithLz4) {
  WriteAndCheck(path_, Compression::kLz4, 1000, 10, 400, 4);
}

TEST_F(McapWriterTest, PutsALargeMessageInAChunkOfItsOwn) {
  WriteAndCheck(path_, Compression::kZstd, 1000, 3, 5000, 3);
}

TEST_F(McapWriterTest, AnEmptyRecordingIsValid) {
  WriteAndCheck(path_, Compression::kNone, 1000, 0, 0, 1);
}

TEST_F(McapWriterTest, ACutFileEndsWithTheLastCompleteChunk) {
  McapWriterOptions options;
  options.chunk_size = 1000;
  McapWriter w(path_, options);
  const std::uint16_t channel = w.AddChannel(w.AddSchema("pkg/msg/T", "ros2msg", ""), "/a", "cdr");
  const Bytes data(300, 7);
  for (int i = 0; i < 4; ++i) w.Write(channel, 0, i, i, data.data(), data.size());
  // Not closed: what a killed recorder leaves.
  const Bytes f = ReadFile(path_);
  const auto records = Records(f, kMcapMagic.size(), f.size());
  ASSERT_EQ(records.size(), 3u);  // header, one chunk, its message index
  EXPECT_EQ(records[1].opcode, static_cast<std::uint8_t>(Opcode::kChunk));
  EXPECT_EQ(w.message_count(), 4u);
  EXPECT_EQ(w.bytes_written(), f.size());
}

TEST_F(McapWriterTest, AnUnwritablePathIsAnErrorNamingIt) {
  const std::string path = "/nonexistent-folder/x.mcap";
  try {
    McapWriter w(path, McapWriterOptions());
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ChunkCompressionTest, NamesRoundTrip) {
  for (const char* name : {"none", "lz4", "zstd"}) {
    ASSERT_TRUE(CompressionFromName(name).has_value()) << name;
    EXPECT_EQ(CompressionName(*CompressionFromName(name)), name);
  }
  EXPECT_FALSE(CompressionFromName("gzip").has_value());
}

TEST(ChunkCompressionTest, RefusesAWrongStatedSize) {
  const Bytes data(1000, 3);
  for (const Compression c : {Compression::kLz4, Compression::kZstd, Compression::kNone}) {
    Bytes packed, plain;
    Compress(c, data.data(), data.size(), packed);
    Decompress(c, packed.data(), packed.size(), data.size(), plain);
    EXPECT_EQ(plain, data);
    EXPECT_THROW(Decompress(c, packed.data(), packed.size(), data.size() + 1, plain),
                 CompressionError);
  }
}

}  // namespace
}  // namespace xhmap::mcap
