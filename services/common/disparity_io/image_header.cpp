#include "services/common/disparity_io/image_header.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <utility>

namespace xhmap::io {
namespace {

constexpr std::uint32_t kMaxPngSide = 0x7fffffffu;  // PNG spec: 2^31 - 1
// Header bytes read for the formats whose header sits at the start; a PNM
// header may hold comments.
constexpr std::size_t kPrefixBytes = 4096;
constexpr std::size_t kMaxPfmHeaderBytes = 256;
// JPEG segments before the frame header (EXIF, ICC profiles, ...) are
// skipped up to this offset [bytes].
constexpr std::uint64_t kMaxJpegScanBytes = std::uint64_t{16} << 20;

ImageHeaderError Fail(const std::string& path, const std::string& problem) {
  return ImageHeaderError(path + ": " + problem);
}

std::string SizeText(long long width, long long height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

std::uint32_t Big32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
std::uint16_t Big16(const unsigned char* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t Little32(const unsigned char* p) {
  return (std::uint32_t{p[3]} << 24) | (std::uint32_t{p[2]} << 16) | (std::uint32_t{p[1]} << 8) |
         std::uint32_t{p[0]};
}
std::uint16_t Little16(const unsigned char* p) {
  return static_cast<std::uint16_t>((p[1] << 8) | p[0]);
}

// CRC-32 as PNG chunks use it (ISO 3309, reflected polynomial 0xedb88320).
std::uint32_t Crc32(const unsigned char* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xffffffffu;
}

// --- PNG ---------------------------------------------------------------------

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                        '\r', '\n', 0x1a, '\n'};

ImageHeader ParsePng(const std::string& path, const std::string& head) {
  // Signature (8), IHDR length (4), "IHDR" (4), 13 data bytes, CRC (4).
  constexpr std::size_t kHeaderBytes = 33;
  if (head.size() < kHeaderBytes) {
    throw Fail(path, "garbled PNG header: " + std::to_string(head.size()) +
                         " bytes, expected at least " + std::to_string(kHeaderBytes));
  }
  const auto* p = reinterpret_cast<const unsigned char*>(head.data());
  if (Big32(p + 8) != 13 || std::memcmp(p + 12, "IHDR", 4) != 0) {
    throw Fail(path, "garbled PNG header: the first chunk is not a 13-byte IHDR");
  }
  if (Crc32(p + 12, 17) != Big32(p + 29)) {
    throw Fail(path, "garbled PNG header: the IHDR checksum does not match");
  }
  const std::uint32_t width = Big32(p + 16);
  const std::uint32_t height = Big32(p + 20);
  if (width == 0 || height == 0 || width > kMaxPngSide || height > kMaxPngSide) {
    throw Fail(path, "garbled PNG header: size " + SizeText(width, height) +
                         " (each side must be 1 to 2^31-1)");
  }
  const int depth = p[24];
  const int colour = p[25];
  int channels = 0;
  bool depth_ok = false;
  switch (colour) {
    case 0:  // grey
      channels = 1;
      depth_ok = depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
      break;
    case 2:  // RGB
      channels = 3;
      depth_ok = depth == 8 || depth == 16;
      break;
    case 3:  // palette
      channels = 1;
      depth_ok = depth == 1 || depth == 2 || depth == 4 || depth == 8;
      break;
    case 4:  // grey + alpha
      channels = 2;
      depth_ok = depth == 8 || depth == 16;
      break;
    case 6:  // RGBA
      channels = 4;
      depth_ok = depth == 8 || depth == 16;
      break;
    default:
      break;
  }
  if (!depth_ok || p[26] != 0 || p[27] != 0 || p[28] > 1) {
    throw Fail(path, "garbled PNG header: bit depth " + std::to_string(depth) + ", colour type " +
                         std::to_string(colour) + ", methods " + std::to_string(p[26]) + "/" +
                         std::to_string(p[27]) + "/" + std::to_string(p[28]));
  }
  ImageHeader h;
  h.format = ImageFileFormat::kPng;
  h.width_px = static_cast<int>(width);
  h.height_px = static_cast<int>(height);
  h.channels = channels;
  h.bit_depth = depth;
  return h;
}

// --- PNM and PFM: whitespace-separated ASCII tokens --------------------------

// Reads header tokens from 'text' starting at 'pos'.
class TokenReader {
 public:
  TokenReader(const std::string& text, std::size_t pos, bool comments)
      : text_(text), pos_(pos), comments_(comments) {}

  // The next token, or "" when the text ends first. Leaves pos() on the
  // character after it.
  std::string Next() {
    while (pos_ < text_.size()) {
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (std::isspace(c)) {
        ++pos_;
      } else if (comments_ && c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    // A token that runs to the end of what was read may continue beyond it.
    if (pos_ == text_.size()) return "";
    return text_.substr(begin, pos_ - begin);
  }

  std::size_t pos() const { return pos_; }

 private:
  const std::string& text_;
  std::size_t pos_;
  bool comments_;
};

// A positive decimal integer of digits only; 0 when 'token' is not one.
// Values past 2^31 - 1 come back as 2^31 so that the size check names them.
long long PositiveInteger(const std::string& token) {
  if (token.empty() || token.size() > 32) return 0;
  long long value = 0;
  for (char c : token) {
    if (c < '0' || c > '9') return 0;
    value = std::min<long long>(value * 10 + (c - '0'), 1LL << 31);
  }
  return value;
}

// Width and height [px] of a PNM or PFM header ('format' names it in the
// errors): two positive integers up to the side limit.
std::pair<int, int> HeaderSize(const std::string& path, const std::string& format,
                               const std::string& width_text, const std::string& height_text) {
  const long long width = PositiveInteger(width_text);
  const long long height = PositiveInteger(height_text);
  if (width == 0 || height == 0) {
    throw Fail(path, "garbled " + format + " header: size '" + width_text + "' x '" + height_text +
                         "', expected two positive integers");
  }
  if (width > kMaxPngSide || height > kMaxPngSide) {
    throw Fail(path,
               format + " header declares " + width_text + "x" + height_text + ", out of range");
  }
  return {static_cast<int>(width), static_cast<int>(height)};
}

ImageHeader ParsePnm(const std::string& path, const std::string& head) {
  const char kind = head[1];
  TokenReader tokens(head, 2, true);
  const std::string width_text = tokens.Next();
  const std::string height_text = tokens.Next();
  const bool bitmap = kind == '1' || kind == '4';
  const std::string maxval_text = bitmap ? "1" : tokens.Next();
  if (width_text.empty() || height_text.empty() || maxval_text.empty()) {
    throw Fail(path, "garbled PNM header: width, height and maximum value not found in its first " +
                         std::to_string(kPrefixBytes) + " bytes");
  }
  const auto [width, height] = HeaderSize(path, "PNM", width_text, height_text);
  const long long maxval = PositiveInteger(maxval_text);
  if (maxval == 0 || maxval > 65535) {
    throw Fail(path, "garbled PNM header: maximum value '" + maxval_text + "', expected 1..65535");
  }
  ImageHeader h;
  h.format = ImageFileFormat::kPnm;
  h.width_px = width;
  h.height_px = height;
  h.channels = kind == '3' || kind == '6' ? 3 : 1;
  h.bit_depth = bitmap ? 1 : maxval > 255 ? 16 : 8;
  if (kind >= '4') {
    // Binary: one whitespace character after the last token, then the raster.
    const std::uint64_t w = static_cast<std::uint64_t>(width);
    const std::uint64_t row = bitmap ? (w + 7) / 8 : w * h.channels * (h.bit_depth / 8);
    h.raster_offset = tokens.pos() + 1;
    h.raster_bytes = row * static_cast<std::uint64_t>(height);
  }
  return h;
}

ImageHeader ParsePfm(const std::string& path, const std::string& head) {
  const std::string text = head.substr(0, std::min(head.size(), kMaxPfmHeaderBytes));
  if (text.size() < 3 || !std::isspace(static_cast<unsigned char>(text[2]))) {
    throw Fail(path, "garbled PFM header: the type must be 'Pf' or 'PF' on a line of its own");
  }
  TokenReader tokens(text, 3, false);
  const std::string width_text = tokens.Next();
  const std::string height_text = tokens.Next();
  const std::string scale_text = tokens.Next();
  if (width_text.empty() || height_text.empty() || scale_text.empty()) {
    throw Fail(path, "garbled PFM header: width, height and scale not found in its first " +
                         std::to_string(kMaxPfmHeaderBytes) + " bytes");
  }
  const auto [width, height] = HeaderSize(path, "PFM", width_text, height_text);
  char* end = nullptr;
  const double scale = std::strtod(scale_text.c_str(), &end);
  if (end != scale_text.c_str() + scale_text.size() || !std::isfinite(scale) || scale == 0.0) {
    throw Fail(path, "garbled PFM header: scale '" + scale_text +
                         "', expected a finite non-zero number (its sign gives the byte order)");
  }
  ImageHeader h;
  h.format = ImageFileFormat::kPfm;
  h.width_px = width;
  h.height_px = height;
  h.channels = head[1] == 'F' ? 3 : 1;
  h.bit_depth = 32;
  h.pfm_scale = scale;
  // The single whitespace character after the scale ends the header.
  h.raster_offset = tokens.pos() + 1;
  h.raster_bytes = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) *
                   static_cast<std::uint64_t>(h.channels) * 4u;
  return h;
}

// --- BMP ---------------------------------------------------------------------

ImageHeader ParseBmp(const std::string& path, const std::string& head) {
  const auto* p = reinterpret_cast<const unsigned char*>(head.data());
  if (head.size() < 26) throw Fail(path, "garbled BMP header: too short");
  const std::uint32_t info_size = Little32(p + 14);
  long long width = 0;
  long long height = 0;
  int bits = 0;
  if (info_size == 12) {
    width = Little16(p + 18);
    height = Little16(p + 20);
    bits = Little16(p + 24);
  } else if (info_size >= 40 && info_size <= 124 && head.size() >= 30) {
    width = static_cast<std::int32_t>(Little32(p + 18));
    // Negative: rows stored top to bottom.
    height = std::llabs(static_cast<std::int32_t>(Little32(p + 22)));
    bits = Little16(p + 28);
  } else {
    throw Fail(path, "garbled BMP header: info header of " + std::to_string(info_size) + " bytes");
  }
  if (width <= 0 || height <= 0 || width > kMaxPngSide || height > kMaxPngSide) {
    throw Fail(path, "garbled BMP header: size " + SizeText(width, height));
  }
  ImageHeader h;
  h.format = ImageFileFormat::kBmp;
  h.width_px = static_cast<int>(width);
  h.height_px = static_cast<int>(height);
  h.channels = bits == 32 ? 4 : bits >= 16 ? 3 : 1;
  h.bit_depth = 8;
  return h;
}

// --- JPEG --------------------------------------------------------------------

bool IsFrameMarker(int marker) {
  // SOF0..SOF15 except DHT (C4), JPG (C8) and DAC (CC).
  return marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
}

ImageHeader ParseJpeg(const std::string& path, std::istream& in) {
  in.clear();
  in.seekg(2);
  std::uint64_t offset = 2;
  while (offset < kMaxJpegScanBytes) {
    int byte = in.get();
    if (byte != 0xff) {
      if (byte == EOF) break;
      throw Fail(path, "garbled JPEG: no marker at byte " + std::to_string(offset));
    }
    int marker = in.get();
    ++offset;
    while (marker == 0xff) {  // fill bytes
      marker = in.get();
      ++offset;
    }
    ++offset;
    if (marker == EOF) break;
    if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd8)) continue;  // no length
    if (marker == 0xd9 || marker == 0xda) {
      throw Fail(path, "garbled JPEG: no frame header before the image data");
    }
    unsigned char length_bytes[2];
    if (!in.read(reinterpret_cast<char*>(length_bytes), 2)) break;
    const std::uint16_t length = Big16(length_bytes);
    if (length < 2) throw Fail(path, "garbled JPEG: segment length " + std::to_string(length));
    if (IsFrameMarker(marker)) {
      unsigned char frame[6];
      if (length < 8 || !in.read(reinterpret_cast<char*>(frame), 6)) {
        throw Fail(path, "garbled JPEG: frame header too short");
      }
      const int height = Big16(frame + 1);
      const int width = Big16(frame + 3);
      if (width == 0 || height == 0) {
        throw Fail(path, "JPEG frame header declares " + SizeText(width, height) +
                             " (a height given later in the data is not supported)");
      }
      ImageHeader h;
      h.format = ImageFileFormat::kJpeg;
      h.width_px = width;
      h.height_px = height;
      h.channels = frame[5];
      h.bit_depth = frame[0];
      return h;
    }
    offset += length;
    in.seekg(static_cast<std::streamoff>(offset));
  }
  throw Fail(path, "garbled JPEG: no frame header in the first " +
                       std::to_string(std::min<std::uint64_t>(offset, kMaxJpegScanBytes)) +
                       " bytes");
}

}  // namespace

const char* ToString(ImageFileFormat format) {
  switch (format) {
    case ImageFileFormat::kPng:
      return "PNG";
    case ImageFileFormat::kPnm:
      return "PNM";
    case ImageFileFormat::kPfm:
      return "PFM";
    case ImageFileFormat::kJpeg:
      return "JPEG";
    case ImageFileFormat::kBmp:
      return "BMP";
  }
  return "?";
}

ImageHeader ReadImageHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Fail(path, "cannot be opened for reading");
  std::string head(kPrefixBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  if (in.bad()) throw Fail(path, "cannot be read");
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto* p = reinterpret_cast<const unsigned char*>(head.data());
  if (head.size() >= kPngSignature.size() &&
      std::memcmp(p, kPngSignature.data(), kPngSignature.size()) == 0) {
    return ParsePng(path, head);
  }
  if (head.size() >= 2 && head[0] == 'P' && (head[1] == 'f' || head[1] == 'F')) {
    return ParsePfm(path, head);
  }
  if (head.size() >= 3 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6' &&
      std::isspace(static_cast<unsigned char>(head[2]))) {
    return ParsePnm(path, head);
  }
  if (head.size() >= 3 && p[0] == 0xff && p[1] == 0xd8 && p[2] == 0xff) {
    return ParseJpeg(path, in);
  }
  if (head.size() >= 2 && head[0] == 'B' && head[1] == 'M') return ParseBmp(path, head);
  throw Fail(path, head.empty() ? "is empty, expected an image"
                                : "not a PNG, PNM (PGM/PPM), PFM, JPEG or BMP file; other formats "
                                  "are refused because their size cannot be checked before "
                                  "decoding");
}

void CheckImageSize(const std::string& path, int width_px, int height_px,
                    const ImageSizeLimit& limit) {
  if (width_px < 1 || height_px < 1 || width_px > limit.max_width_px ||
      height_px > limit.max_height_px) {
    throw Fail(path, "image of " + SizeText(width_px, height_px) + " px exceeds the limit of " +
                         SizeText(limit.max_width_px, limit.max_height_px) +
                         " px (max_image_width x max_image_height)");
  }
}

void CheckFileHoldsRaster(const std::string& path, const ImageHeader& h) {
  if (h.raster_bytes == 0) return;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : -1;
  if (size < 0 || static_cast<std::uint64_t>(size) < h.raster_offset + h.raster_bytes) {
    throw Fail(path, std::string("truncated ") + ToString(h.format) + ": the header declares " +
                         SizeText(h.width_px, h.height_px) + " (" + std::to_string(h.raster_bytes) +
                         " bytes of raster) but the file holds " +
                         std::to_string(size < 0 ? 0 : size) + " bytes in all");
  }
}

ImageHeader ReadCheckedImageHeader(const std::string& path, const ImageSizeLimit& limit) {
  const ImageHeader h = ReadImageHeader(path);
  CheckImageSize(path, h.width_px, h.height_px, limit);
  CheckFileHoldsRaster(path, h);
  return h;
}

bool DecodedSizeMatches(const ImageHeader& header, int width_px, int height_px) {
  return (width_px == header.width_px && height_px == header.height_px) ||
         (width_px == header.height_px && height_px == header.width_px);
}

}  // namespace xhmap::io
