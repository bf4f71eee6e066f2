#include "services/common/config/replay_option.h"

#include <filesystem>
#include <system_error>

#include "services/common/mcap/mcap_reader.h"

namespace xhmap::config {
namespace {

// The fastest playback offered: beyond it a recording is better played with
// rate 0.
constexpr double kMaxRate = 1000.0;

std::string NextToFile(const Dictionary& d, const std::string& path) {
  const std::filesystem::path p(path);
  std::error_code error;
  if (p.is_absolute() || !std::filesystem::is_regular_file(d.source(), error)) return path;
  return (std::filesystem::path(d.source()).parent_path() / p).lexically_normal().string();
}

}  // namespace

mcap::ReplayOptions ReadReplayOptions(const Dictionary& d, const ReplaySource& source) {
  mcap::ReplayOptions o;
  o.path = d.GetString("path");
  if (o.path.empty()) throw d.Error("path", "empty; expected an MCAP file");
  o.path = NextToFile(d, o.path);
  o.topic = d.GetString("topic", source.default_topic);
  if (o.topic.empty() || o.topic.front() != '/') {
    throw d.Error("topic", "'" + o.topic + "' is not a ROS topic name (it starts with '/')");
  }
  o.rate = d.GetDouble("rate", 1.0, Range<double>{0.0, kMaxRate});
  o.loop = d.GetBool("loop", false);
  if (source.can_step) o.step = d.GetBool("step", false);
  std::string problem;
  try {
    problem = mcap::FindReplayProblem(o.path, o.topic, source.schema_name);
  } catch (const mcap::McapError& e) {
    throw d.Error("path", e.what());
  }
  if (!problem.empty()) throw d.Error("topic", problem);
  return o;
}

}  // namespace xhmap::config
