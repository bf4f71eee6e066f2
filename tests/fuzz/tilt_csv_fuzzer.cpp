// A tilt log as xhmap-tilt's csv source reads it: ParseTiltCsv, then the
// replay (CsvTiltSource::Next) once and looping, over a week of calls. The
// documented failure is TiltSourceError; anything else escaping, rows out
// of order or out of range, or replayed samples off the caller's clock, is
// a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>

#include "services/common/geometry/angles.h"
#include "services/tilt/core/csv_source.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

constexpr double kSlack_rad = 1e-6;

void Replay(const xhmap::tilt::TiltLog& log, bool loop) {
  std::optional<xhmap::tilt::CsvTiltSource> source;
  try {
    source.emplace(log, loop);
  } catch (const xhmap::tilt::TiltSourceError&) {
    return;
  }
  // [s] on the caller's clock: a service started a while after boot.
  constexpr double kStart_s = 5000.0;
  constexpr double kOffsets_s[] = {0.0, 0.001, 0.02, 0.02, 0.5, 1.0, 7.5, 60.0, 3600.0, 604800.0};
  double last_stamp_s = -INFINITY;
  for (const double offset_s : kOffsets_s) {
    const std::optional<xhmap::tilt::TiltSample> s = source->Next(kStart_s + offset_s);
    if (!s) continue;
    XHMAP_FUZZ_CHECK(std::isfinite(s->stamp_s));
    // Rows are strictly increasing; their replayed stamps may round equal.
    XHMAP_FUZZ_CHECK(s->stamp_s >= last_stamp_s);
    last_stamp_s = s->stamp_s;
  }
  xhmap::fuzz::Keep(source->Finished());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  xhmap::tilt::TiltLog log;
  try {
    log = xhmap::tilt::ParseTiltCsv(in, "fuzz.csv");
  } catch (const xhmap::tilt::TiltSourceError&) {
    return 0;
  }
  for (std::size_t i = 0; i < log.samples.size(); ++i) {
    const xhmap::tilt::TiltSample& s = log.samples[i];
    XHMAP_FUZZ_CHECK(std::isfinite(s.stamp_s));
    if (i > 0) XHMAP_FUZZ_CHECK(s.stamp_s > log.samples[i - 1].stamp_s);
    if (log.format == xhmap::tilt::CsvFormat::kAngles) {
      XHMAP_FUZZ_CHECK(std::abs(s.roll_rad) <= xhmap::geometry::kPi + kSlack_rad);
      XHMAP_FUZZ_CHECK(std::abs(s.pitch_rad) <= xhmap::geometry::kPi / 2 + kSlack_rad);
    }
  }
  Replay(log, false);
  Replay(log, true);
  return 0;
}
