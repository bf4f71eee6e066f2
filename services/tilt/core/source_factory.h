#ifndef XHMAP_TILT_SOURCE_FACTORY_H_
#define XHMAP_TILT_SOURCE_FACTORY_H_

#include <memory>

#include "services/common/mcap/recording_playback.h"
#include "services/tilt/core/csv_source.h"
#include "services/tilt/core/iio_source.h"
#include "services/tilt/core/simulated_source.h"
#include "services/tilt/core/tilt_source.h"

namespace xhmap::tilt {

// kMcap: a recorded rt/tilt/imu played by the node as recorded (no
// TiltSource, no filtering: the samples were filtered when recorded).
enum class SourceKind { kSimulated, kCsv, kIio, kMcap };

// Lower-case name as used in configuration files: simulated, csv, iio, mcap.
const char* ToString(SourceKind kind);

struct SourceOptions {
  SourceKind kind = SourceKind::kSimulated;
  SimulatedSourceOptions simulated;  // used when kind is kSimulated
  CsvSourceOptions csv;              // used when kind is kCsv
  IioSourceOptions iio;              // used when kind is kIio
  mcap::ReplayOptions mcap;          // used when kind is kMcap
};

// Builds the source 'options.kind' names. Throws TiltSourceError when it
// cannot be opened, and for kMcap (which the node plays itself).
std::unique_ptr<TiltSource> CreateTiltSource(const SourceOptions& options);

}  // namespace xhmap::tilt

#endif  // XHMAP_TILT_SOURCE_FACTORY_H_
