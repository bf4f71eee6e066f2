#ifndef XHMAP_GRID_XH_MAP_H_
#define XHMAP_GRID_XH_MAP_H_

#include <cstdint>
#include <vector>

// The XH-map as data: its layout and counts, as the obstacle core fills it
// and clients receive it. The histogram stages are in services/obstacle/xh.
namespace xhmap::grid {

// Column bands x disparity bins (paper section 4.2: 20 bands of 32 px,
// levels 4..24). Bins are centred on disparity levels: bin i covers
// [min + (i - 1/2) w, min + (i + 1/2) w), so with w = 1 px an integer
// disparity d falls in the bin whose centre is d.
struct XhMapOptions {
  int band_count = 20;
  double min_disparity_px = 9.0;   // [px] centre of the first bin
  double max_disparity_px = 40.0;  // [px] centre of the last bin
  double bin_width_px = 1.0;       // [px]
};

// Throws std::invalid_argument naming the first unusable value (bins must
// tile [min, max] exactly, the lower edge must be above 0, at most 254 bins).
void ValidateXhMapOptions(const XhMapOptions& options);

// Bands and bins of an XH-map for one image width. Band b covers columns
// [BandBegin(b), BandEnd(b)): column u belongs to band u * N / W.
class XhMapLayout {
 public:
  XhMapLayout() = default;
  // Throws std::invalid_argument for bad options or a width below band_count.
  XhMapLayout(const XhMapOptions& options, int image_width);

  int bands() const { return bands_; }
  int bins() const { return bins_; }
  int cells() const { return bands_ * bins_; }
  int image_width() const { return width_; }
  double bin_width_px() const { return bin_width_; }
  double min_disparity_px() const { return min_disparity_; }

  // Disparities binned are [RangeLow(), RangeHigh()); both are single
  // precision, like the disparities they are compared with.
  float RangeLow() const { return range_lo_; }
  float RangeHigh() const { return range_hi_; }
  // Bin of a disparity, or -1 outside the range (NaN included). Computed in
  // single precision; every implementation of the XH-map uses this.
  int BinOf(float d) const {
    if (!(d >= range_lo_ && d < range_hi_)) return -1;
    const int bin = static_cast<int>((d - range_lo_) * inv_bin_width_);
    return bin < bins_ - 1 ? bin : bins_ - 1;
  }
  float inv_bin_width() const { return inv_bin_width_; }
  double BinCentre(int bin) const { return min_disparity_ + bin * bin_width_; }
  double BinLowEdge(int bin) const { return BinCentre(bin) - 0.5 * bin_width_; }
  double BinHighEdge(int bin) const { return BinCentre(bin) + 0.5 * bin_width_; }

  int BandBegin(int band) const { return (band * width_ + bands_ - 1) / bands_; }
  int BandEnd(int band) const { return BandBegin(band + 1); }
  int BandOf(int column) const { return column * bands_ / width_; }
  // Mean column of the band [px].
  double BandCentre(int band) const { return 0.5 * (BandBegin(band) + BandEnd(band) - 1); }

  int Index(int band, int bin) const { return band * bins_ + bin; }

 private:
  int bands_ = 0;
  int bins_ = 0;
  int width_ = 0;
  double min_disparity_ = 0.0;
  double bin_width_ = 1.0;
  float range_lo_ = 0.0f;
  float range_hi_ = 0.0f;
  float inv_bin_width_ = 1.0f;
};

// An XH-map: per (band, bin) cell the number of obstacle pixels, with the
// sums needed for exact centroids, and the floor pixels seen there (the
// evidence for free space). Layout of every array: [band * bins + bin].
struct XhMap {
  XhMapLayout layout;
  std::vector<std::uint32_t> counts;
  // Floor pixels attributed to the bin of the floor line at their row.
  std::vector<std::uint32_t> floor_counts;
  std::vector<double> column_sum;     // sum of u over the cell's pixels [px]
  std::vector<double> disparity_sum;  // sum of d over the cell's pixels [px]

  // Sets the layout and zeroes the arrays; allocates only when they grow.
  void Reset(const XhMapLayout& new_layout);
  std::uint32_t Count(int band, int bin) const { return counts[layout.Index(band, bin)]; }
  std::uint64_t TotalCount() const;
};

}  // namespace xhmap::grid

#endif  // XHMAP_GRID_XH_MAP_H_
