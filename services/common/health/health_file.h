#ifndef XHMAP_HEALTH_HEALTH_FILE_H_
#define XHMAP_HEALTH_HEALTH_FILE_H_

#include <optional>
#include <string>
#include <string_view>

// The last diagnostics status of a service as a small file, for a health
// check that needs no DDS (a container engine's HEALTHCHECK): the service
// rewrites it with every report, the check judges its age and level.
namespace xhmap::health {

// diagnostic_msgs/DiagnosticStatus levels as numbers: OK 0, WARN 1,
// ERROR 2, STALE 3. ERROR and above are unhealthy.
inline constexpr int kErrorLevel = 2;
inline constexpr int kMaxLevel = 3;

// A status file is a few lines; anything longer is not one.
inline constexpr std::size_t kMaxFileBytes = 4096;

struct Record {
  int level = 0;        // 0..kMaxLevel
  double time_s = 0.0;  // when reported [s since the Unix epoch]
  std::string message;  // one line
};

// The file's text, three lines: "level L", "time T", "message M". A newline
// in the message becomes a space, so the message stays one line.
std::string FormatRecord(const Record& record);

// The record in 'text' as FormatRecord writes it, or std::nullopt with
// what is wrong in 'error' (a level outside 0..kMaxLevel, a time that is
// not a finite number, a missing or unknown line).
std::optional<Record> ParseRecord(std::string_view text, std::string* error);

struct Verdict {
  bool healthy = false;
  std::string reason;  // one line, for the engine's health log
};

// Healthy when 'record' was reported at most 'max_age_s' from 'now_s'
// (either way: a time ahead of the clock by more is as suspect as an old
// one) and its level is below kErrorLevel.
Verdict Judge(const Record& record, double now_s, double max_age_s);

// Judge() of the file at 'path': a missing, unreadable, oversized or
// garbled file is unhealthy, with the reason.
Verdict JudgeFile(const std::string& path, double now_s, double max_age_s);

// Replaces the file at 'path' with 'record' so that a reader sees the old
// file or the new one, never a part: writes a temporary file beside it and
// renames it over 'path'. Returns false with the reason in 'error'.
bool WriteRecord(const std::string& path, const Record& record, std::string* error);

}  // namespace xhmap::health

#endif  // XHMAP_HEALTH_HEALTH_FILE_H_
