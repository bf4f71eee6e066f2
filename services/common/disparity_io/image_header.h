#ifndef XHMAP_IO_IMAGE_HEADER_H_
#define XHMAP_IO_IMAGE_HEADER_H_

#include <cstdint>
#include <stdexcept>
#include <string>

namespace xhmap::io {

// Image file headers, read without decoding the image, so that a size a file
// merely claims is refused before anything is allocated. OpenCV's own guard
// is no substitute: it is one process-wide pixel count (2^30 by default), set
// through environment variables read once, and it lets a 500 KB PNG expand
// to 16384x16384x16 bit. No image codec here: options and readers of every
// layer can use it.

inline constexpr int kDefaultMaxImageSidePx = 8192;

// The largest image a file reader decodes [px]: width <= max_width_px and
// height <= max_height_px.
struct ImageSizeLimit {
  int max_width_px = kDefaultMaxImageSidePx;
  int max_height_px = kDefaultMaxImageSidePx;
};

enum class ImageFileFormat {
  kPng,
  kPnm,  // PBM, PGM, PPM (P1..P6)
  kPfm,  // Pf (grey) or PF (colour) floats
  kJpeg,
  kBmp,
};

// What a header declares.
struct ImageHeader {
  ImageFileFormat format = ImageFileFormat::kPng;
  int width_px = 0;
  int height_px = 0;
  int channels = 0;   // samples per pixel as stored (a palette index counts as one)
  int bit_depth = 0;  // [bit] per sample: PNG 1..16, PNM 1, 8 or 16, PFM 32, JPEG 8..16, BMP 8
  // Uncompressed rasters (PFM, binary PNM): where the raster starts and how
  // many bytes the header implies; 0 bytes for formats that compress.
  std::uint64_t raster_offset = 0;
  std::uint64_t raster_bytes = 0;
  double pfm_scale = 0.0;  // PFM only: non-zero, negative = little-endian
};

// A header that cannot be read, is garbled, or declares more than the limit.
// The message starts with the path and names what was found.
class ImageHeaderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads the header of a PNG, PNM, PFM, JPEG or BMP file, chosen by its first
// bytes, not its name. Any other content is refused: its size cannot be
// known before decoding. PNG: the signature and an IHDR chunk with a valid
// checksum, width and height 1..2^31-1, a valid bit depth and colour type.
// PFM: "Pf" or "PF", two positive integers and a finite non-zero scale, each
// followed by one whitespace character. Throws ImageHeaderError.
ImageHeader ReadImageHeader(const std::string& path);

// Throws ImageHeaderError naming 'path', the size and the limit unless
// 1 <= width_px <= limit.max_width_px and 1 <= height_px <= limit.max_height_px.
void CheckImageSize(const std::string& path, int width_px, int height_px,
                    const ImageSizeLimit& limit);

// Throws ImageHeaderError unless the file holds header.raster_bytes after
// header.raster_offset (uncompressed rasters; nothing to check otherwise).
void CheckFileHoldsRaster(const std::string& path, const ImageHeader& header);

// ReadImageHeader, CheckImageSize, then CheckFileHoldsRaster. What passes can
// be decoded without allocating more than the limit allows. Throws
// ImageHeaderError.
ImageHeader ReadCheckedImageHeader(const std::string& path, const ImageSizeLimit& limit);

// True when a decoded width x height is what 'header' declared, or its
// transpose (a decoder applying an EXIF orientation). Callers check the
// decoded image with this and CheckImageSize as well.
bool DecodedSizeMatches(const ImageHeader& header, int width_px, int height_px);

// "PNG", "PNM", "PFM", "JPEG", "BMP".
const char* ToString(ImageFileFormat format);

}  // namespace xhmap::io

#endif  // XHMAP_IO_IMAGE_HEADER_H_
