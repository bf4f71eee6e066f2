#ifndef XHMAP_XH_ROLL_COMPENSATION_H_
#define XHMAP_XH_ROLL_COMPENSATION_H_

#include <opencv2/core.hpp>

namespace xhmap::xh {

struct RollCompensationOptions {
  bool enabled = true;
  // |measured - calibrated| roll at or below this is not compensated [rad];
  // the floor spread absorbs it.
  double deadband_rad = 0.0;
};

// The in-plane rotation about the principal point that turns a frame taken
// with roll 'measured' into the frame the camera would have taken with roll
// 'calibrated'. With angle a = measured - calibrated, a pixel (u, v) of the
// measured frame lands at
//   u' = cx + cos a (u - cx) - sin a (v - cy)
//   v' = cy + sin a (u - cx) + cos a (v - cy)
// (roll positive = left side up, so a rolled camera sees the floor rising
// to the right; this turns it back). Roll about the optical axis keeps
// depth, so disparities are carried over unchanged.
struct ImageRotation {
  double angle_rad = 0.0;
  double cos_a = 1.0;
  double sin_a = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;

  // Where pixel (u, v) of the measured frame goes.
  void Forward(double u, double v, double& u_out, double& v_out) const {
    u_out = cx_px + cos_a * (u - cx_px) - sin_a * (v - cy_px);
    v_out = cy_px + sin_a * (u - cx_px) + cos_a * (v - cy_px);
  }
  // Where pixel (u', v') of the compensated frame comes from.
  void Inverse(double u, double v, double& u_out, double& v_out) const {
    u_out = cx_px + cos_a * (u - cx_px) + sin_a * (v - cy_px);
    v_out = cy_px - sin_a * (u - cx_px) + cos_a * (v - cy_px);
  }
};

ImageRotation RollCompensation(double measured_roll_rad, double calibrated_roll_rad, double cx_px,
                               double cy_px);

// True when nearest-neighbour sampling maps every pixel of a width x height
// image onto itself (every displacement below half a pixel).
bool IsIdentity(const ImageRotation& rotation, int width, int height);

// Reference implementation: dst(u', v') = src(round(Inverse(u', v'))),
// 0 (no match) where that falls outside the image. Nearest neighbour only,
// disparities are never interpolated. src is CV_32FC1 or CV_8UC1; dst gets
// the same size and type (reallocated only if it differs). src and dst must
// not share data.
void CompensateRoll(const cv::Mat& src, const ImageRotation& rotation, cv::Mat& dst);

}  // namespace xhmap::xh

#endif  // XHMAP_XH_ROLL_COMPENSATION_H_
