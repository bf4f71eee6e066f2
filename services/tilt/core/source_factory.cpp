#include "services/tilt/core/source_factory.h"

namespace xhmap::tilt {

const char* ToString(SourceKind kind) {
  switch (kind) {
    case SourceKind::kSimulated:
      return "simulated";
    case SourceKind::kCsv:
      return "csv";
    case SourceKind::kIio:
      return "iio";
    case SourceKind::kMcap:
      return "mcap";
  }
  return "unknown";
}

std::unique_ptr<TiltSource> CreateTiltSource(const SourceOptions& options) {
  switch (options.kind) {
    case SourceKind::kSimulated:
      return std::make_unique<SimulatedTiltSource>(options.simulated);
    case SourceKind::kCsv:
      return std::make_unique<CsvTiltSource>(options.csv);
    case SourceKind::kIio:
      return std::make_unique<IioTiltSource>(options.iio);
    case SourceKind::kMcap:
      throw TiltSourceError("source mcap: a recording is played by the node, not read as samples");
  }
  throw TiltSourceError("unknown tilt source kind");
}

}  // namespace xhmap::tilt
