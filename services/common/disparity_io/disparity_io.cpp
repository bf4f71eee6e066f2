#include "services/common/disparity_io/disparity_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace xhmap::io {
namespace {

std::string LowerExtension(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

DisparityIoError Fail(const std::string& path, const std::string& problem) {
  return DisparityIoError(path + ": " + problem);
}

bool HostIsLittleEndian() {
  const std::uint16_t one = 1;
  std::uint8_t first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

float ValidOrZero(float d) { return std::isfinite(d) && d > 0.0f ? d : 0.0f; }

// --- PFM ---------------------------------------------------------------------

// The header of a disparity file: read, within 'limit', and for PFM and
// binary PGM in the file in full, all before anything is allocated.
ImageHeader CheckedHeader(const std::string& path, const ImageSizeLimit& limit) {
  try {
    return ReadCheckedImageHeader(path, limit);
  } catch (const ImageHeaderError& e) {
    throw DisparityIoError(e.what());
  }
}

cv::Mat ReadPfm(const std::string& path, const ImageSizeLimit& limit) {
  const ImageHeader header = CheckedHeader(path, limit);
  if (header.format != ImageFileFormat::kPfm) {
    throw Fail(path, std::string("not a PFM file (a ") + ToString(header.format) +
                         " file; a disparity PFM starts with 'Pf')");
  }
  if (header.channels != 1) {
    throw Fail(path, "colour PFM ('PF') has three channels; a disparity PFM is 'Pf'");
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(header.raster_offset));
  if (!in) throw Fail(path, "cannot be read");
  const int width = header.width_px;
  const int height = header.height_px;
  const bool file_little = header.pfm_scale < 0.0;
  const bool swap = file_little != HostIsLittleEndian();

  cv::Mat out(height, width, CV_32FC1);
  std::vector<char> raw(static_cast<std::size_t>(width) * sizeof(float));
  // PFM stores rows from the bottom of the image to the top.
  for (int r = height - 1; r >= 0; --r) {
    in.read(raw.data(), static_cast<std::streamsize>(raw.size()));
    if (in.gcount() != static_cast<std::streamsize>(raw.size())) {
      throw Fail(path, "truncated PFM raster (expected " + std::to_string(width) + "x" +
                           std::to_string(height) + " floats)");
    }
    float* row = out.ptr<float>(r);
    for (int u = 0; u < width; ++u) {
      char* p = raw.data() + static_cast<std::size_t>(u) * sizeof(float);
      if (swap) {
        std::swap(p[0], p[3]);
        std::swap(p[1], p[2]);
      }
      float d = 0.0f;
      std::memcpy(&d, p, sizeof(float));
      row[u] = ValidOrZero(d);
    }
  }
  return out;
}

void WritePfm(const std::string& path, const cv::Mat& disparity) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw Fail(path, "cannot be opened for writing");
  const bool little = HostIsLittleEndian();
  out << "Pf\n"
      << disparity.cols << " " << disparity.rows << "\n"
      << (little ? "-1.0" : "1.0") << "\n";
  for (int r = disparity.rows - 1; r >= 0; --r) {
    out.write(reinterpret_cast<const char*>(disparity.ptr<float>(r)),
              static_cast<std::streamsize>(disparity.cols * sizeof(float)));
  }
  if (!out) throw Fail(path, "write failed");
}

// --- PNG / PGM ---------------------------------------------------------------

cv::Mat ReadRaster(const std::string& path, const ImageSizeLimit& limit) {
  const ImageHeader header = CheckedHeader(path, limit);
  if (header.format != ImageFileFormat::kPng && header.format != ImageFileFormat::kPnm) {
    throw Fail(path, std::string("is a ") + ToString(header.format) +
                         " file; a disparity image is PNG or PGM");
  }
  cv::Mat raw;
  try {
    raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw Fail(path, std::string("cannot be decoded: ") + e.what());
  }
  if (raw.empty()) throw Fail(path, "not a readable PNG/PGM image");
  // The decoder reads the header again itself; what it made must be what was
  // checked.
  if (!DecodedSizeMatches(header, raw.cols, raw.rows)) {
    throw Fail(path, "decoded to " + std::to_string(raw.cols) + "x" + std::to_string(raw.rows) +
                         " but its header declares " + std::to_string(header.width_px) + "x" +
                         std::to_string(header.height_px));
  }
  if (raw.channels() != 1) {
    throw Fail(path,
               "has " + std::to_string(raw.channels()) + " channels; a disparity image has one");
  }
  return raw;
}

void WriteRaster(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw Fail(path, std::string("cannot be encoded: ") + e.what());
  }
  if (!ok) throw Fail(path, "cannot be written");
}

cv::Mat FromRaster(const std::string& path, const cv::Mat& raw, DisparityFormat format,
                   double scale16) {
  const int depth = raw.depth();
  cv::Mat out;
  switch (format) {
    case DisparityFormat::kPlain8:
      if (depth != CV_8U) throw Fail(path, "expected an 8-bit image for plain8 disparity");
      raw.convertTo(out, CV_32F);
      return out;
    case DisparityFormat::kKitti16:
      if (depth != CV_16U) throw Fail(path, "expected a 16-bit image for KITTI disparity");
      raw.convertTo(out, CV_32F, 1.0 / 256.0);
      return out;
    case DisparityFormat::kPlain16:
      if (depth != CV_16U) throw Fail(path, "expected a 16-bit image for plain16 disparity");
      raw.convertTo(out, CV_32F, scale16);
      return out;
    default:
      throw Fail(path, "internal: not a raster format");
  }
}

std::uint16_t To16(float d, double inv_scale) {
  if (!(d > 0.0f) || !std::isfinite(d)) return 0;
  const double v = std::round(static_cast<double>(d) * inv_scale);
  // A valid disparity stays valid: it never rounds to the no-match value 0.
  return static_cast<std::uint16_t>(std::clamp(v, 1.0, 65535.0));
}

cv::Mat ToRaster(const cv::Mat& disparity, DisparityFormat format, double scale16) {
  if (format == DisparityFormat::kPlain8) {
    cv::Mat out(disparity.size(), CV_8UC1);
    for (int r = 0; r < disparity.rows; ++r) {
      const float* in = disparity.ptr<float>(r);
      std::uint8_t* o = out.ptr<std::uint8_t>(r);
      for (int u = 0; u < disparity.cols; ++u) {
        const float d = ValidOrZero(in[u]);
        o[u] = static_cast<std::uint8_t>(std::min(255.0f, std::round(d)));
      }
    }
    return out;
  }
  const double inv_scale = format == DisparityFormat::kKitti16 ? 256.0 : 1.0 / scale16;
  cv::Mat out(disparity.size(), CV_16UC1);
  for (int r = 0; r < disparity.rows; ++r) {
    const float* in = disparity.ptr<float>(r);
    std::uint16_t* o = out.ptr<std::uint16_t>(r);
    for (int u = 0; u < disparity.cols; ++u) o[u] = To16(in[u], inv_scale);
  }
  return out;
}

void CheckScale(const std::string& path, DisparityFormat format, double scale16) {
  if (format == DisparityFormat::kPlain16 && !(std::isfinite(scale16) && scale16 > 0.0)) {
    throw Fail(path, "plain16 scale must be positive and finite");
  }
}

}  // namespace

cv::Mat ReadDisparity(const std::string& path, DisparityFormat format, double scale16,
                      const ImageSizeLimit& limit) {
  CheckScale(path, format, scale16);
  const std::string ext = LowerExtension(path);
  if (format == DisparityFormat::kPfm || (format == DisparityFormat::kAuto && ext == ".pfm")) {
    return ReadPfm(path, limit);
  }
  const cv::Mat raw = ReadRaster(path, limit);
  if (format == DisparityFormat::kAuto) {
    if (raw.depth() == CV_8U) {
      format = DisparityFormat::kPlain8;
    } else if (raw.depth() == CV_16U) {
      format = DisparityFormat::kKitti16;
    } else {
      throw Fail(path, "unsupported pixel depth; expected 8 or 16 bits");
    }
  }
  return FromRaster(path, raw, format, scale16);
}

void WriteDisparity(const std::string& path, const cv::Mat& disparity, DisparityFormat format,
                    double scale16) {
  if (disparity.empty() || disparity.type() != CV_32FC1) {
    throw Fail(path, "disparity to write must be a non-empty CV_32FC1 image");
  }
  CheckScale(path, format, scale16);
  const std::string ext = LowerExtension(path);
  if (format == DisparityFormat::kAuto) {
    if (ext == ".pfm") {
      format = DisparityFormat::kPfm;
    } else if (ext == ".png") {
      format = DisparityFormat::kKitti16;
    } else if (ext == ".pgm") {
      format = DisparityFormat::kPlain8;
    } else {
      throw Fail(path, "cannot pick a disparity format from extension '" + ext +
                           "' (expected .pfm, .png or .pgm)");
    }
  }
  if (format == DisparityFormat::kPfm) {
    WritePfm(path, disparity);
    return;
  }
  if (format != DisparityFormat::kPlain8 && ext != ".png") {
    throw Fail(path, "16-bit disparity needs a .png file");
  }
  if (format == DisparityFormat::kPlain8 && ext != ".png" && ext != ".pgm") {
    throw Fail(path, "8-bit disparity needs a .png or .pgm file");
  }
  WriteRaster(path, ToRaster(disparity, format, scale16));
}

}  // namespace xhmap::io
