#ifndef XHMAP_SERVICE_RECORDING_PLAYER_H_
#define XHMAP_SERVICE_RECORDING_PLAYER_H_

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <string>

#include "services/common/dds/checked_type.h"
#include "services/common/dds/endpoints.h"
#include "services/common/dds/events.h"
#include "services/common/dds/stop_signal.h"
#include "services/common/mcap/recording_playback.h"
#include "services/common/service/diagnostics.h"

namespace xhmap::service {

// What a line on standard input did while a stepped replay waited.
enum class StepInput { kLine, kNothing, kEnd };

// Waits up to 'timeout' for one line on standard input and consumes it;
// kEnd at end of input (or when it cannot be read).
StepInput WaitForStepLine(std::chrono::milliseconds timeout);

// Counts of one replay, for the diagnostics.
struct ReplayCounts {
  std::uint64_t published = 0;
  std::uint64_t dropped = 0;    // samples DDS refused to write
  std::uint64_t malformed = 0;  // recorded bytes that do not deserialize as the type
  std::uint64_t pass = 0;       // 0 on the first pass through the file
};

// Adds the replay's state to a diagnostics status: source "mcap", the file,
// topic, progress and counts; warns about a truncated file and bad samples.
void AddReplayStatus(const mcap::ReplayOptions& options, const mcap::RecordingPlayback& playback,
                     const ReplayCounts& counts, Status& status);

// Plays one topic of a recording on a DDS writer: the recorded CDR bytes are
// deserialized into the generated type (bytes that do not deserialize are
// counted and skipped) and written unchanged, header stamps included, each
// at its recorded time (mcap::RecordingPlayback). Before the first message
// it waits for a matched reader, so that a subscriber started with it gets
// the recording from its first message.
template <typename PubSubType>
class RecordingPlayer {
 public:
  using Message = typename PubSubType::type;
  // The largest recorded sample deserialized [bytes]: the readers' default.
  static constexpr std::uint32_t kMaxSampleBytes = dds::ReaderLimits{}.max_sample_bytes;

  // Opens the file (throws mcap::McapError).
  RecordingPlayer(const mcap::ReplayOptions& options, dds::Writer<PubSubType>& writer,
                  std::string program)
      : options_(options), playback_(options), writer_(writer), program_(std::move(program)) {}

  // Plays until 'stop', the end of the file (without loop) or the end of
  // standard input (step). Calls tick(now) at least every 100 ms, for the
  // diagnostics. Returns the exit status: 0. Throws mcap::McapError for a
  // file corrupt past its first message.
  template <typename Tick>
  int Run(dds::StopSignal& stop, Tick&& tick) {
    using Clock = std::chrono::steady_clock;
    constexpr auto kPoll = std::chrono::milliseconds(100);
    std::cerr << program_ << ": replaying " << options_.topic << " of " << options_.path << " -> "
              << writer_.get()->get_topic()->get_name() << "; waiting for a reader\n";
    while (!stop.stopped() && writer_.matched_readers() == 0) {
      tick(Clock::now());
      stop.WaitFor(kPoll);
    }
    if (stop.stopped()) return 0;
    const double start_s = mcap::ReplayStart(WallTime());
    playback_.Start(start_s);
    std::cerr << program_ << ": a reader matched; "
              << (options_.step ? std::string("one message per line on standard input")
                                : "the recording starts at " + std::to_string(start_s))
              << "\n";
    mcap::DueMessage due;
    bool input_ended = false;
    while (!stop.stopped() && !input_ended && playback_.Next(WallTime(), due)) {
      if (options_.step) {
        StepInput input = StepInput::kNothing;
        while (!stop.stopped() && (input = WaitForStepLine(kPoll)) == StepInput::kNothing) {
          tick(Clock::now());
        }
        input_ended = input == StepInput::kEnd;
        if (input != StepInput::kLine) continue;
      } else {
        for (double wait_s = due.due_s - WallTime(); wait_s > 0 && !stop.stopped();
             wait_s = due.due_s - WallTime()) {
          stop.WaitFor(std::chrono::duration_cast<std::chrono::nanoseconds>(
              std::chrono::duration<double>(std::min(wait_s, 0.1))));
          tick(Clock::now());
        }
        if (stop.stopped()) break;
      }
      Publish(*due.message, due.pass);
      tick(Clock::now());
    }
    if (playback_.truncated()) std::cerr << program_ << ": " << playback_.truncation() << "\n";
    std::cerr << program_ << ": " << (stop.stopped() ? "stopped" : "replay finished") << " after "
              << counts_.published << " published messages\n";
    return 0;
  }

  void AddStatus(Status& status) const { AddReplayStatus(options_, playback_, counts_, status); }
  const ReplayCounts& counts() const { return counts_; }

 private:
  void Publish(const mcap::McapMessage& recorded, std::uint64_t pass) {
    counts_.pass = pass;
    if (dds::DeserializeBytes<PubSubType>(recorded.data.data(), recorded.data.size(), message_,
                                          kMaxSampleBytes) != dds::Received::kOk) {
      ++counts_.malformed;
      dds::Log().Warn("replay_malformed",
                      "a recorded " + options_.topic + " message does not deserialize; skipped");
      return;
    }
    if (writer_.Write(message_)) {
      ++counts_.published;
    } else {
      ++counts_.dropped;
    }
  }

  mcap::ReplayOptions options_;
  mcap::RecordingPlayback playback_;
  dds::Writer<PubSubType>& writer_;
  std::string program_;
  Message message_;
  ReplayCounts counts_;
};

}  // namespace xhmap::service

#endif  // XHMAP_SERVICE_RECORDING_PLAYER_H_
