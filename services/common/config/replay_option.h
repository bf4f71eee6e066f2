#ifndef XHMAP_CONFIG_REPLAY_OPTION_H_
#define XHMAP_CONFIG_REPLAY_OPTION_H_

#include <string>

#include "services/common/config/dictionary.h"
#include "services/common/mcap/recording_playback.h"

namespace xhmap::config {

// What a service's 'mcap' source section plays.
struct ReplaySource {
  std::string default_topic;  // e.g. "/stereo/disparity"
  std::string schema_name;    // the topic's type, e.g. "stereo_msgs/msg/DisparityImage"
  bool can_step = false;      // whether the 'step' key is offered
};

// Reads a source section of recording playback:
//   path: FILE.mcap          (required; relative to the configuration file)
//   topic: /stereo/disparity (the ROS topic name as recorded)
//   rate: 1.0                (speed against the recording, 0..1000; 0: no waiting)
//   loop: false
//   step: false              (only where 'source.can_step')
// and checks that the file is MCAP and holds a 'cdr' message of the schema
// on the topic (reading it up to that first message). Throws ConfigError
// naming the key path and the file.
mcap::ReplayOptions ReadReplayOptions(const Dictionary& d, const ReplaySource& source);

}  // namespace xhmap::config

#endif  // XHMAP_CONFIG_REPLAY_OPTION_H_
