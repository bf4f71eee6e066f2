#ifndef XHMAP_OBSTACLE_DETECT_INPUTS_H_
#define XHMAP_OBSTACLE_DETECT_INPUTS_H_

#include <string>
#include <vector>

// What xhmap-detect reads: disparity files, folders of them, or one MCAP
// recording.
namespace xhmap::obstacle {

enum class InputKind {
  kDisparityFile,  // .png (8 or 16 bit, KITTI), .pgm, .pfm
  kMcap,           // .mcap, a recording of xhmap-record
};

// By the extension, in any case. Throws std::invalid_argument naming the
// file for any other extension.
InputKind KindOfInput(const std::string& path);

// Natural order: runs of digits compare as numbers (frame_9 before
// frame_10; with equal values the shorter run, i.e. fewer leading zeros,
// first), everything else byte by byte.
bool NaturalLess(const std::string& a, const std::string& b);

// The inputs in the order they are processed: files as given, each folder
// replaced by its disparity files in natural order. Throws
// std::invalid_argument naming the path for a path that does not exist, a
// folder without disparity files, an unknown extension, or an MCAP file
// given with any other input.
std::vector<std::string> ExpandInputs(const std::vector<std::string>& inputs);

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_DETECT_INPUTS_H_
