#include "services/common/mcap/mcap_reader.h"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/mcap/chunk_compression.h"
#include "services/common/mcap/crc32.h"
#include "services/common/mcap/mcap_records.h"
#include "services/common/mcap/mcap_writer.h"
#include "services/common/testing/temp_dir.h"

namespace xhmap::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

// A Chunk record's fields before its compression name [bytes].
constexpr std::uint64_t kChunkFixedBytes = 8 + 8 + 8 + 4 + 4;

struct Sent {
  std::string topic;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  Bytes data;
};

Bytes ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteFile(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// Writes 'count' messages of growing size on two channels; returns them.
std::vector<Sent> WriteRecording(const std::string& path, Compression compression, int count,
                                 std::size_t chunk_size) {
  McapWriterOptions options;
  options.compression = compression;
  options.chunk_size = chunk_size;
  McapWriter w(path, options);
  const std::uint16_t grid = w.AddSchema("nav_msgs/msg/OccupancyGrid", "ros2msg", "int8[] data");
  const std::uint16_t imu = w.AddSchema("sensor_msgs/msg/Imu", "ros2msg", "float64 x");
  const std::uint16_t a = w.AddChannel(grid, "/obstacles/grid", "cdr", {{"k", "v"}});
  const std::uint16_t b = w.AddChannel(imu, "/tilt/imu", "cdr");
  std::vector<Sent> sent;
  for (int i = 0; i < count; ++i) {
    Sent s{i % 3 == 0 ? "/tilt/imu" : "/obstacles/grid", static_cast<std::uint32_t>(i), 1000u + i,
           500u + i, Bytes(static_cast<std::size_t>(20 + 7 * i))};
    for (std::size_t k = 0; k < s.data.size(); ++k) s.data[k] = static_cast<std::uint8_t>(i + k);
    w.Write(i % 3 == 0 ? b : a, s.sequence, s.log_time, s.publish_time, s.data.data(),
            s.data.size());
    sent.push_back(std::move(s));
  }
  w.Close();
  return sent;
}

// Reads every message; the end state is left in 'reader'.
std::vector<McapMessage> ReadAll(McapReader& reader) {
  std::vector<McapMessage> out;
  McapMessage m;
  while (reader.Next(m)) out.push_back(m);
  return out;
}

void ExpectSame(const McapMessage& got, const Sent& want) {
  ASSERT_NE(got.channel, nullptr);
  EXPECT_EQ(got.channel->topic, want.topic);
  EXPECT_EQ(got.channel->message_encoding, "cdr");
  ASSERT_NE(got.schema, nullptr);
  EXPECT_EQ(got.schema->name,
            want.topic == "/tilt/imu" ? "sensor_msgs/msg/Imu" : "nav_msgs/msg/OccupancyGrid");
  EXPECT_EQ(got.schema->encoding, "ros2msg");
  EXPECT_EQ(got.sequence, want.sequence);
  EXPECT_EQ(got.log_time, want.log_time);
  EXPECT_EQ(got.publish_time, want.publish_time);
  EXPECT_EQ(got.data, want.data);
}

// A file laid out by hand: magic, header, 'records', a Data End.
Bytes HandMade(const Bytes& records) {
  Bytes f(kMcapMagic.begin(), kMcapMagic.end());
  AppendHeader(f, "ros2", "test");
  f.insert(f.end(), records.begin(), records.end());
  AppendDataEnd(f, 0);
  return f;
}

Bytes SchemaAndChannel() {
  Bytes r;
  AppendSchema(r, Schema{1, "sensor_msgs/msg/Imu", "ros2msg", "x"});
  AppendChannel(r, Channel{1, 1, "/tilt/imu", "cdr", {}});
  return r;
}

// A Chunk record of uncompressed 'records' with the given CRC field.
Bytes ChunkOf(const Bytes& records, std::uint32_t crc) {
  Bytes c;
  AppendChunkHead(c, 0, 0, records.size(), crc, "", records.size());
  c.insert(c.end(), records.begin(), records.end());
  return c;
}

class McapReaderTest : public ::testing::Test {
 protected:
  std::string Put(const Bytes& bytes, const std::string& name = "hand.mcap") {
    const std::string path = dir_.File(name);
    WriteFile(path, bytes.data(), bytes.size());
    return path;
  }
  testing::TempDir dir_{"mcap_reader"};
};

class McapReaderRoundTrip : public McapReaderTest,
                            public ::testing::WithParamInterface<Compression> {};

TEST_P(McapReaderRoundTrip, ReadsBackWhatTheWriterWrote) {
  const std::string path = dir_.File("round.mcap");
  // 300-byte chunks: several chunks, and messages in each.
  const std::vector<Sent> sent = WriteRecording(path, GetParam(), 40, 300);
  McapReader reader(path);
  EXPECT_EQ(reader.profile(), "ros2");
  EXPECT_EQ(reader.library(), "xhmap-record");
  const std::vector<McapMessage> got = ReadAll(reader);
  EXPECT_EQ(reader.end(), McapEnd::kDataEnd);
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < got.size(); ++i) ExpectSame(got[i], sent[i]);
  EXPECT_EQ(reader.channels().at(1).metadata.at("k"), "v");
  EXPECT_LT(reader.position(), reader.file_size());  // the summary is not read

  reader.Rewind();
  const std::vector<McapMessage> again = ReadAll(reader);
  ASSERT_EQ(again.size(), sent.size());
  ExpectSame(again.back(), sent.back());
}

INSTANTIATE_TEST_SUITE_P(AllCompressions, McapReaderRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd));

TEST_F(McapReaderTest, ACutAtAnyByteYieldsACompletePrefixAndSaysTruncated) {
  for (const Compression compression : {Compression::kNone, Compression::kZstd}) {
    const std::string whole = dir_.File("whole.mcap");
    const std::vector<Sent> sent = WriteRecording(whole, compression, 12, 120);
    const Bytes f = ReadFile(whole);
    // One copy cut shorter byte by byte, from whole to empty.
    const std::string path = dir_.File("cut.mcap");
    WriteFile(path, f.data(), f.size());
    std::size_t last_count = sent.size();
    for (std::size_t cut = f.size() + 1; cut-- > 0;) {
      ASSERT_EQ(truncate(path.c_str(), static_cast<off_t>(cut)), 0);
      if (cut < kMcapMagic.size()) {
        EXPECT_THROW(McapReader{path}, McapError) << "cut " << cut;
        continue;
      }
      try {
        McapReader reader(path);  // the messages point into it
        const std::vector<McapMessage> got = ReadAll(reader);
        const McapEnd end = reader.end();
        if (end == McapEnd::kTruncated) {
          EXPECT_NE(reader.end_detail().find("truncated"), std::string::npos);
        } else {
          EXPECT_EQ(end, McapEnd::kDataEnd) << "cut " << cut;
          EXPECT_EQ(got.size(), sent.size());
        }
        if (cut == f.size()) {
          EXPECT_EQ(end, McapEnd::kDataEnd);
        }
        ASSERT_LE(got.size(), last_count) << "cut " << cut;
        for (std::size_t i = 0; i < got.size(); ++i) ExpectSame(got[i], sent[i]);
        last_count = got.size();
      } catch (const McapError& e) {
        ADD_FAILURE() << "cut " << cut << ": " << e.what();
      }
    }
    EXPECT_EQ(last_count, 0u);
  }
}

TEST_F(McapReaderTest, ABadChunkCrcIsAnErrorAndAZeroCrcIsNotChecked) {
  Bytes records = SchemaAndChannel();
  const Bytes payload = {1, 2, 3, 4};
  AppendMessage(records, 1, 0, 10, 10, payload.data(), payload.size());
  const std::uint32_t crc = Crc32Of(records.data(), records.size());
  {
    McapReader good(Put(HandMade(ChunkOf(records, crc))));
    EXPECT_EQ(ReadAll(good).size(), 1u);
  }
  Bytes flipped = records;
  flipped.back() ^= 0x40;
  try {
    McapReader bad(Put(HandMade(ChunkOf(flipped, crc))));
    McapMessage m;
    bad.Next(m);
    ADD_FAILURE() << "no error for a bad CRC";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("CRC"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hand.mcap"), std::string::npos) << e.what();
    // The chunk follows the magic and a Header of two 4-character strings.
    EXPECT_EQ(e.offset(), kMcapMagic.size() + kRecordPrefixBytes + 2 * (4 + 4));
  }
  McapReader unchecked(Put(HandMade(ChunkOf(flipped, 0))));
  const auto got = ReadAll(unchecked);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data.back(), 4 ^ 0x40);
}

TEST_F(McapReaderTest, BadMagicMissingAndEmptyFilesAreErrors) {
  Bytes f = HandMade({});
  f[1] = 'X';
  EXPECT_THROW(McapReader{Put(f)}, McapError);
  EXPECT_THROW(McapReader{Put({})}, McapError);
  EXPECT_THROW(McapReader{dir_.File("absent.mcap")}, McapError);
  EXPECT_THROW(McapReader{dir_.path().string()}, McapError);  // a folder
  try {
    McapReader reader(dir_.File("absent.mcap"));
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.mcap: at byte 0: cannot open"), std::string::npos)
        << e.what();
  }
  Bytes no_header(kMcapMagic.begin(), kMcapMagic.end());
  AppendDataEnd(no_header, 0);
  EXPECT_THROW(McapReader{Put(no_header)}, McapError);
}

TEST_F(McapReaderTest, ChunkSizesAreCheckedAgainstTheLimit) {
  Bytes records = SchemaAndChannel();
  const Bytes payload(100, 7);
  AppendMessage(records, 1, 0, 10, 10, payload.data(), payload.size());
  const std::string path = Put(HandMade(ChunkOf(records, 0)));
  McapReaderOptions at_limit;
  at_limit.max_chunk_bytes = records.size();
  McapReader fits(path, at_limit);
  EXPECT_EQ(ReadAll(fits).size(), 1u);

  McapReaderOptions below;
  below.max_chunk_bytes = records.size() - 1;
  McapReader too_big(path, below);
  McapMessage m;
  EXPECT_THROW(too_big.Next(m), McapError);
  EXPECT_EQ(too_big.end(), McapEnd::kError);
  EXPECT_FALSE(too_big.Next(m));
}

TEST_F(McapReaderTest, LengthsThatOverrunTheirContainerAreErrors) {
  McapMessage m;
  // A record in a chunk claiming more than the chunk holds.
  Bytes records = SchemaAndChannel();
  const Bytes payload = {9, 9};
  AppendMessage(records, 1, 0, 10, 10, payload.data(), payload.size());
  Bytes long_record = records;
  long_record[long_record.size() - payload.size() - kMessageFieldsBytes - 8] += 1;
  McapReader a(Put(HandMade(ChunkOf(long_record, 0)), "a.mcap"));
  EXPECT_THROW(a.Next(m), McapError);

  // A string length past its record's end.
  Bytes schema;
  AppendSchema(schema, Schema{1, "n", "ros2msg", ""});
  schema[kRecordPrefixBytes + 2] = 0xff;  // the name's length
  McapReader b(Put(HandMade(schema), "b.mcap"));
  EXPECT_THROW(b.Next(m), McapError);

  // A chunk's records field longer than the chunk record.
  Bytes chunk = ChunkOf(records, 0);
  chunk[kRecordPrefixBytes + 8 + 8 + 8 + 4 + 4 + 0] += 1;  // past the empty compression name
  McapReader c(Put(HandMade(chunk), "c.mcap"));
  EXPECT_THROW(c.Next(m), McapError);

  // A chunk too short for its records' size field, naming a long compression.
  for (const std::uint64_t length : {kChunkFixedBytes + 7, kChunkFixedBytes + 8}) {
    Bytes shortened = {static_cast<std::uint8_t>(Opcode::kChunk)};
    for (int i = 0; i < 8; ++i) shortened.push_back(static_cast<std::uint8_t>(length >> (8 * i)));
    Bytes content(length, 0);
    content[kChunkFixedBytes - 1] = 0x7f;  // compression name of ~2 GB
    shortened.insert(shortened.end(), content.begin(), content.end());
    McapReader e(Put(HandMade(shortened), "e.mcap"));
    EXPECT_THROW(e.Next(m), McapError) << "chunk length " << length;
  }

  // A record length past the end of the file is a cut, not an error.
  Bytes cut = HandMade(records);
  cut.resize(cut.size() - kRecordPrefixBytes - 4);  // drop the Data End
  cut[cut.size() - payload.size() - kMessageFieldsBytes - 8] += 100;
  McapReader d(Put(cut, "d.mcap"));
  EXPECT_EQ(ReadAll(d).size(), 0u);
  EXPECT_EQ(d.end(), McapEnd::kTruncated);
}

TEST_F(McapReaderTest, UnknownOpcodesAreSkippedAndUnknownReferencesRefused) {
  Bytes records = SchemaAndChannel();
  const Bytes unknown = {0x80, 3, 0, 0, 0, 0, 0, 0, 0, 'a', 'b', 'c'};
  records.insert(records.end(), unknown.begin(), unknown.end());
  const Bytes payload = {5};
  AppendMessage(records, 1, 0, 10, 10, payload.data(), payload.size());
  Bytes in_chunk = ChunkOf(records, 0);
  in_chunk.insert(in_chunk.end(), unknown.begin(), unknown.end());
  McapReader reader(Put(HandMade(in_chunk)));
  const auto got = ReadAll(reader);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data, payload);
  EXPECT_EQ(reader.end(), McapEnd::kDataEnd);

  McapMessage m;
  Bytes orphan;
  AppendMessage(orphan, 7, 0, 10, 10, payload.data(), payload.size());
  McapReader no_channel(Put(HandMade(orphan), "orphan.mcap"));
  EXPECT_THROW(no_channel.Next(m), McapError);

  Bytes no_schema;
  AppendChannel(no_schema, Channel{1, 4, "/x", "cdr", {}});
  McapReader missing(Put(HandMade(no_schema), "missing.mcap"));
  EXPECT_THROW(missing.Next(m), McapError);

  Bytes brotli;
  AppendChunkHead(brotli, 0, 0, 0, 0, "brotli", 0);
  McapReader unsupported(Put(HandMade(brotli), "brotli.mcap"));
  try {
    unsupported.Next(m);
    ADD_FAILURE() << "no error for an unknown compression";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("'brotli'"), std::string::npos) << e.what();
  }
}

TEST_F(McapReaderTest, AFileWithNoDataEndIsTruncatedAfterItsMessages) {
  Bytes f = HandMade(SchemaAndChannel());
  const Bytes payload = {1};
  f.resize(f.size() - kRecordPrefixBytes - 4);
  AppendMessage(f, 1, 0, 10, 10, payload.data(), payload.size());
  McapReader reader(Put(f));
  EXPECT_EQ(ReadAll(reader).size(), 1u);
  EXPECT_EQ(reader.end(), McapEnd::kTruncated);
  EXPECT_NE(reader.end_detail().find("no Data End"), std::string::npos) << reader.end_detail();
}

}  // namespace
}  // namespace xhmap::mcap
