#ifndef XHMAP_PICTURES_DRAWING_H_
#define XHMAP_PICTURES_DRAWING_H_

#include <string>

#include <opencv2/core.hpp>

// The look shared by every picture: colours, font and text.
namespace xhmap::pictures {

inline const cv::Scalar kBackground(255, 255, 255);
inline const cv::Scalar kInk(40, 40, 40);
inline const cv::Scalar kFaint(200, 200, 200);
inline constexpr double kSmallText = 0.4;  // font scale of labels

// printf-style formatting of one number, e.g. Format("%.1f m", 2.5).
std::string Format(const char* format, double x);

// Writes 'text' with its baseline starting at 'at'.
void Text(cv::Mat& image, const std::string& text, cv::Point at, double scale = kSmallText,
          const cv::Scalar& colour = kInk);

// Writes a PNG; throws std::runtime_error naming the file on failure.
void WritePng(const std::string& path, const cv::Mat& image);

// Writes an image in the format its extension names (.png, .pgm, ...);
// throws std::runtime_error naming the file and 'what' it holds on failure.
void WriteImage(const std::string& path, const cv::Mat& image, const std::string& what);

}  // namespace xhmap::pictures

#endif  // XHMAP_PICTURES_DRAWING_H_
