#ifndef XHMAP_TRACKING_OCCLUSION_H_
#define XHMAP_TRACKING_OCCLUSION_H_

// Whether a detection can explain why a track was not seen: it covers the
// track's columns, nearer (an occluder) or at the track's depth (the two
// obstacles merged into one group of the XH-map).
namespace xhmap::tracking {

// Where an obstacle lies in the image, as the tracker knows it.
struct ImageFootprint {
  double u_px = 0.0;     // [px] centre column
  double d_px = 0.0;     // [px] disparity of its centre, > 0
  double width_m = 0.0;  // [m] across the optical axis
  double depth_m = 0.0;  // [m] along it
};

enum class Cover {
  kNone,       // the columns do not overlap, or the detection is behind
  kInFront,    // the detection is nearer and covers some of the columns
  kSameDepth,  // the depths overlap and so do the columns: merged
};

// How 'detection' covers 'track'. Columns overlap when the centres are less
// than the two half-widths apart (half-width in px = width_m d / (2 B));
// depths overlap when the depths Z = f B / d are less than half the two
// extents plus 'depth_slack_m' apart. 'baseline_m' is B.
Cover CoverOf(const ImageFootprint& detection, const ImageFootprint& track, double focal_px,
              double baseline_m, double depth_slack_m);

}  // namespace xhmap::tracking

#endif  // XHMAP_TRACKING_OCCLUSION_H_
