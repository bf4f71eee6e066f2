#ifndef XHMAP_MCAP_RECORDING_PLAYBACK_H_
#define XHMAP_MCAP_RECORDING_PLAYBACK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "services/common/mcap/mcap_reader.h"

// Playing one topic of a recording back on the recorded clock: what the
// camera's and the tilt service's 'mcap' sources share, so that the two
// stay in step.
namespace xhmap::mcap {

// How a recording is played back (the keys of a service's source.mcap
// section).
struct ReplayOptions {
  std::string path;   // the MCAP file
  std::string topic;  // ROS topic name as recorded, e.g. "/stereo/disparity"
  // Speed against the recording: 1 as recorded, 2 twice as fast; 0 plays
  // every message at once, with no waiting.
  double rate = 1.0;
  bool loop = false;  // start again at the end of the file
  bool step = false;  // one message per request (the camera: one line on stdin)
};

// Both services align their start to the wall clock's whole seconds
// [s], so that replays started in the same second play in step.
inline constexpr double kReplayAlign_s = 1.0;

// The start rule: the wall time [s since the epoch] at which the first
// message of the file (on any topic) plays, for a replay ready at
// 'ready_s': the next whole multiple of kReplayAlign_s at least
// kReplayAlign_s / 2 after it.
double ReplayStart(double ready_s);

// Why 'path' cannot be played for 'topic', or "" when it can: the file
// must hold a message on 'topic' with message encoding 'cdr' and schema
// 'schema_name'. Reads from the start until the first such message. Throws
// McapError for a file that is not MCAP or is corrupt before that message.
std::string FindReplayProblem(const std::string& path, const std::string& topic,
                              const std::string& schema_name);

// One message due on the wall clock.
struct DueMessage {
  const McapMessage* message = nullptr;  // valid until the next call of Next
  double due_s = 0.0;                    // [s since the epoch] when it should be published
  std::uint64_t pass = 0;  // 0 on the first pass through the file, 1 after a loop, ...
};

// The messages of one topic with the wall time each is due: a message
// logged at t plays at start + (t - origin) / rate, where origin is the log
// time of the file's first message on any topic, so that two playbacks of
// one file with the same start play each message at the same instant.
// When looping, each pass starts 'start' again at the wall time the
// caller gives (ReplayStart of the moment the pass ends).
class RecordingPlayback {
 public:
  // Opens the file (throws McapError).
  explicit RecordingPlayback(const ReplayOptions& options);

  // Sets the wall time the first message plays; call before Next.
  void Start(double start_s) { start_s_ = start_s; }

  // The next message on the topic; false at the end (or when a looping
  // file holds no message on the topic). 'now_s' starts the next pass when
  // the file loops. Throws McapError for a corrupt file; a truncated one
  // ends (or loops) after its last complete message, and truncated() says so.
  bool Next(double now_s, DueMessage& due);

  std::uint64_t played() const { return played_; }
  bool truncated() const { return truncated_; }
  const std::string& truncation() const { return truncation_; }
  // Of the file read so far [0, 1].
  double progress() const;
  const McapReader& reader() const { return reader_; }

 private:
  ReplayOptions options_;
  McapReader reader_;
  McapMessage message_;
  double start_s_ = 0.0;
  bool have_origin_ = false;
  std::uint64_t origin_ns_ = 0;
  std::uint64_t pass_ = 0;
  std::uint64_t played_ = 0;
  std::uint64_t played_this_pass_ = 0;
  bool truncated_ = false;
  std::string truncation_;
};

}  // namespace xhmap::mcap

#endif  // XHMAP_MCAP_RECORDING_PLAYBACK_H_
