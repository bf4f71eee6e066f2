#ifndef XHMAP_OBSTACLE_INPUT_LIMITS_H_
#define XHMAP_OBSTACLE_INPUT_LIMITS_H_

namespace xhmap::obstacle {

// The largest frame accepted [px]; a larger one is refused as kDimensions.
struct FrameLimits {
  unsigned max_width_px = 4096;
  unsigned max_height_px = 4096;
};

// What a remote peer can make the service hold or believe ('limits:').
struct InputLimits {
  FrameLimits frame;  // max_frame_width_px, max_frame_height_px
  // Disparity samples the reader holds before they are taken (a frame that
  // waits behind a newer one is dropped anyway).
  int max_queued_frames = 2;
  int max_writers = 16;  // remote writers per topic matched at once
  // [s] samples stamped further ahead of this machine's clock are refused.
  double max_stamp_ahead_s = 5.0;
  // [MB] above this resident memory the readers are made again, which
  // frees what Fast DDS holds for remote writers (see ObstacleNode).
  double max_resident_mb = 512.0;
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_INPUT_LIMITS_H_
