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
  // IMU samples the reader holds before they are taken. The loop takes them
  // once per frame (every 100 ms at 10 Hz); a 50 Hz tilt stream fills a
  // history of 5 in that time, so any delay pushed samples out unseen. 50
  // hold a second at 50 Hz, at most 50 x 64 KiB (the IMU size limit).
  int max_queued_imu_samples = 50;
  int max_writers = 16;  // remote writers per topic matched at once
  // [s] samples stamped further ahead of this machine's clock are refused.
  double max_stamp_ahead_s = 5.0;
  // [MB] above this resident memory the readers are made again, which
  // frees what Fast DDS holds for remote writers (see ObstacleNode).
  double max_resident_mb = 512.0;
};

}  // namespace xhmap::obstacle

#endif  // XHMAP_OBSTACLE_INPUT_LIMITS_H_
