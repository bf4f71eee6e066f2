#ifndef XHMAP_TESTS_SCENE_EMPTY_FLOOR_CALIBRATION_H_
#define XHMAP_TESTS_SCENE_EMPTY_FLOOR_CALIBRATION_H_

// Test support for the scene tests: the floor calibrated as xhmap-calibrate
// does it, from four frames (0.1 s apart) of a scene of the empty floor.

#include <gtest/gtest.h>

#include "services/camera/scene/scene.h"
#include "services/obstacle/xh/floor_calibration.h"

namespace xhmap::xh::testing {

// Levels 9..48 px; 'tilt' is the camera's at the calibration.
inline FloorCalibration CalibrateEmptyFloor(const scene::SceneOptions& empty_floor,
                                            const geometry::StereoIntrinsics& geometry,
                                            const geometry::RollPitch& tilt) {
  const scene::Scene empty(empty_floor);
  CalibrationOptions o;
  o.min_disparity_px = 9.0;
  o.max_disparity_px = 48.0;
  FloorCalibrator calibrator(o);
  for (int i = 0; i < 4; ++i) calibrator.AddFrame(empty.Render(0.1 * i).disparity);
  const CalibrationResult r = calibrator.Finish(geometry, tilt);
  EXPECT_EQ(r.status, CalibrationStatus::kOk) << r.message;
  return r.calibration;
}

}  // namespace xhmap::xh::testing

#endif  // XHMAP_TESTS_SCENE_EMPTY_FLOOR_CALIBRATION_H_
