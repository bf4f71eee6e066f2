#ifndef XHMAP_TILT_CSV_SOURCE_H_
#define XHMAP_TILT_CSV_SOURCE_H_

#include <cstddef>
#include <istream>
#include <string>
#include <vector>

#include "services/tilt/core/tilt_source.h"

namespace xhmap::tilt {

// What the columns of a tilt log hold.
enum class CsvFormat {
  kAngles,  // header "t,roll,pitch": time [s], roll [rad], pitch [rad]
  kAccel,   // header "t,ax,ay,az": time [s], specific force [m/s^2]
};

// A parsed tilt log: samples in file order with strictly increasing stamps.
struct TiltLog {
  CsvFormat format = CsvFormat::kAngles;
  std::vector<TiltSample> samples;
};

// Stamps a tilt log may hold [s]: within +-kMaxTiltLogStamp_s (room for
// epoch seconds), each row at least kMinTiltLogStep_s after the one before.
inline constexpr double kMaxTiltLogStamp_s = 1e10;
inline constexpr double kMinTiltLogStep_s = 1e-6;

// The longest line a tilt log may hold [characters], not counting its "\n"
// or "\r\n": a longer one is refused before more of it is read.
inline constexpr std::size_t kMaxTiltCsvLineChars = 4096;

// Parses a tilt log. The first line that is neither blank nor a '#'
// comment is the header; every following such line is one row with as many
// comma-separated numbers as the header names. Roll must lie in [-pi, pi]
// and pitch in [-pi/2, pi/2] (radians, not degrees); stamps must keep to
// the bounds above. Every line, comments included, holds at most
// kMaxTiltCsvLineChars characters. Throws TiltSourceError
// "<name>:<line>: <problem>" on the first bad line.
TiltLog ParseTiltCsv(std::istream& in, const std::string& name);

// Reads and parses the file at 'path'; errors name the file.
TiltLog LoadTiltCsv(const std::string& path);

struct CsvSourceOptions {
  std::string path;   // tilt log, see ParseTiltCsv
  bool loop = false;  // start again after the last row
};

// Replays a tilt log in real time: the first Next() call maps the first
// row's stamp to 'now_s', and later rows follow with their original spacing.
// Next() returns the latest row that is due and not yet returned (rows
// overtaken by a slow caller are skipped), stamped on the caller's clock.
// Looping starts the log again one mean row spacing after its last row.
// A clock that is not finite, or so far ahead that the passes through the
// log cannot be counted (past 2^62 rows), gives no row.
class CsvTiltSource : public TiltSource {
 public:
  // Loads options.path; throws TiltSourceError.
  explicit CsvTiltSource(const CsvSourceOptions& options);
  // Throws TiltSourceError for an empty log, stamps ParseTiltCsv would refuse,
  // or for looping fewer than two rows.
  CsvTiltSource(TiltLog log, bool loop);

  std::optional<TiltSample> Next(double now_s) override;
  bool Finished() const override;

  const TiltLog& log() const { return log_; }
  // Rows passed over because a later one was already due.
  std::size_t skipped_rows() const { return skipped_rows_; }

 private:
  TiltLog log_;
  bool loop_ = false;
  double cycle_s_ = 0.0;     // [s] replay time of one pass through the log
  double max_passes_ = 0.0;  // passes the row counter can count
  bool started_ = false;
  double start_s_ = 0.0;
  long long next_row_ = 0;  // index, counted over all passes, of the next row to return
  std::size_t skipped_rows_ = 0;
};

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_CSV_SOURCE_H_
