#include "services/common/mcap/chunk_compression.h"

#include <cstring>

#include <lz4frame.h>
#include <zstd.h>

namespace xhmap::mcap {
namespace {

// Fast levels: a recorder must keep up with the sensors on a small CPU.
constexpr int kZstdLevel = 1;

void CompressZstd(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out) {
  out.resize(ZSTD_compressBound(size));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), data, size, kZstdLevel);
  if (ZSTD_isError(n)) throw CompressionError(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
}

void CompressLz4(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out) {
  LZ4F_preferences_t preferences;
  std::memset(&preferences, 0, sizeof preferences);
  preferences.frameInfo.contentSize = size;
  out.resize(LZ4F_compressFrameBound(size, &preferences));
  const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), data, size, &preferences);
  if (LZ4F_isError(n)) throw CompressionError(std::string("lz4: ") + LZ4F_getErrorName(n));
  out.resize(n);
}

void DecompressZstd(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out) {
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
  if (ZSTD_isError(n)) throw CompressionError(std::string("zstd: ") + ZSTD_getErrorName(n));
  if (n != out.size()) throw CompressionError("zstd: chunk shorter than its stated size");
}

void DecompressLz4(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>& out) {
  LZ4F_dctx* context = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&context, LZ4F_VERSION))) {
    throw CompressionError("lz4: no decompression context");
  }
  std::size_t in_done = 0, out_done = 0, status = 1;
  while (status != 0 && in_done < size && out_done <= out.size()) {
    std::size_t in_size = size - in_done, out_size = out.size() - out_done;
    status = LZ4F_decompress(context, out.data() + out_done, &out_size, data + in_done, &in_size,
                             nullptr);
    if (LZ4F_isError(status)) {
      LZ4F_freeDecompressionContext(context);
      throw CompressionError(std::string("lz4: ") + LZ4F_getErrorName(status));
    }
    if (in_size == 0 && out_size == 0) break;
    in_done += in_size;
    out_done += out_size;
  }
  LZ4F_freeDecompressionContext(context);
  if (status != 0 || out_done != out.size()) {
    throw CompressionError("lz4: chunk does not decompress to its stated size");
  }
}

}  // namespace

std::string CompressionField(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
  }
  return "";
}

std::string CompressionName(Compression compression) {
  return compression == Compression::kNone ? "none" : CompressionField(compression);
}

std::optional<Compression> CompressionFromName(const std::string& name) {
  for (const Compression c : {Compression::kNone, Compression::kLz4, Compression::kZstd}) {
    if (name == CompressionName(c)) return c;
  }
  return std::nullopt;
}

void Compress(Compression compression, const std::uint8_t* data, std::size_t size,
              std::vector<std::uint8_t>& out) {
  switch (compression) {
    case Compression::kNone:
      out.assign(data, data + size);
      return;
    case Compression::kLz4:
      CompressLz4(data, size, out);
      return;
    case Compression::kZstd:
      CompressZstd(data, size, out);
      return;
  }
}

void Decompress(Compression compression, const std::uint8_t* data, std::size_t size,
                std::size_t uncompressed_size, std::vector<std::uint8_t>& out) {
  out.resize(uncompressed_size);
  switch (compression) {
    case Compression::kNone:
      if (size != uncompressed_size) throw CompressionError("uncompressed chunk of wrong size");
      if (size > 0) std::memcpy(out.data(), data, size);
      return;
    case Compression::kLz4:
      DecompressLz4(data, size, out);
      return;
    case Compression::kZstd:
      DecompressZstd(data, size, out);
      return;
  }
}

}  // namespace xhmap::mcap
