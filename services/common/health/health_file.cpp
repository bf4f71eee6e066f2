#include "services/common/health/health_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "services/common/text/fields.h"

namespace xhmap::health {
namespace {

constexpr std::string_view kLevelKey = "level";
constexpr std::string_view kTimeKey = "time";
constexpr std::string_view kMessageKey = "message";

const char* LevelName(int level) {
  static const char* const kNames[] = {"OK", "WARN", "ERROR", "STALE"};
  return level >= 0 && level <= kMaxLevel ? kNames[level] : "?";
}

// The value of a "key value" line, or std::nullopt when the line has
// another key. "key" alone is the empty value.
std::optional<std::string_view> ValueOf(std::string_view line, std::string_view key) {
  if (line.substr(0, key.size()) != key) return std::nullopt;
  const std::string_view rest = line.substr(key.size());
  if (rest.empty()) return rest;
  if (rest.front() != ' ') return std::nullopt;
  return rest.substr(1);
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", s);
  return text;
}

std::string ErrnoText(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}

}  // namespace

std::string FormatRecord(const Record& record) {
  char time[48];
  std::snprintf(time, sizeof time, "%.3f", record.time_s);
  std::string message = record.message;
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::string text;
  text.append(kLevelKey).append(" ").append(std::to_string(record.level)).append("\n");
  text.append(kTimeKey).append(" ").append(time).append("\n");
  text.append(kMessageKey).append(" ").append(message).append("\n");
  return text;
}

std::optional<Record> ParseRecord(std::string_view text, std::string* error) {
  std::vector<std::string> lines = text::Split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  if (lines.size() != 3) {
    *error = "expected 3 lines (level, time, message), found " + std::to_string(lines.size());
    return std::nullopt;
  }
  Record record;
  const auto level = ValueOf(lines[0], kLevelKey);
  const char* level_end = level ? level->data() + level->size() : nullptr;
  if (!level || level->empty() ||
      std::from_chars(level->data(), level_end, record.level).ptr != level_end ||
      record.level < 0 || record.level > kMaxLevel) {
    *error = "line 1 is not 'level N' with N in 0.." + std::to_string(kMaxLevel) + ": '" +
             lines[0] + "'";
    return std::nullopt;
  }
  const auto time = ValueOf(lines[1], kTimeKey);
  if (!time || !text::ParseFinite(*time, &record.time_s)) {
    *error = "line 2 is not 'time S' with S a finite number: '" + lines[1] + "'";
    return std::nullopt;
  }
  const auto message = ValueOf(lines[2], kMessageKey);
  if (!message) {
    *error = "line 3 is not 'message ...': '" + lines[2] + "'";
    return std::nullopt;
  }
  record.message = std::string(*message);
  return record;
}

Verdict Judge(const Record& record, double now_s, double max_age_s) {
  const double age_s = now_s - record.time_s;
  const std::string status =
      std::string("level ") + LevelName(record.level) + " '" + record.message + "'";
  if (age_s > max_age_s) {
    return {false, "stale: last status " + Seconds(age_s) + " ago (at most " + Seconds(max_age_s) +
                       "): " + status};
  }
  if (-age_s > max_age_s) {
    return {false, "last status dated " + Seconds(-age_s) + " ahead of the clock (at most " +
                       Seconds(max_age_s) + "): " + status};
  }
  if (record.level >= kErrorLevel) return {false, status + ", " + Seconds(age_s) + " old"};
  return {true, status + ", " + Seconds(age_s) + " old"};
}

Verdict JudgeFile(const std::string& path, double now_s, double max_age_s) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return {false, ErrnoText("no status file", path)};
  std::string text(kMaxFileBytes + 1, '\0');
  const std::size_t n = std::fread(text.data(), 1, text.size(), f);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) return {false, ErrnoText("cannot read status file", path)};
  if (n > kMaxFileBytes) {
    return {false, "status file " + path + " is over " + std::to_string(kMaxFileBytes) + " bytes"};
  }
  text.resize(n);
  std::string error;
  const auto record = ParseRecord(text, &error);
  if (!record) return {false, "garbled status file " + path + ": " + error};
  return Judge(*record, now_s, max_age_s);
}

bool WriteRecord(const std::string& path, const Record& record, std::string* error) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  const std::string text = FormatRecord(record);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = ErrnoText("cannot create", temporary);
    return false;
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  bool ok = done == text.size();
  if (!ok) *error = ErrnoText("cannot write", temporary);
  if (::close(fd) != 0 && ok) {
    ok = false;
    *error = ErrnoText("cannot write", temporary);
  }
  if (ok && ::rename(temporary.c_str(), path.c_str()) != 0) {
    ok = false;
    *error = ErrnoText("cannot rename " + temporary + " to", path);
  }
  if (!ok) ::unlink(temporary.c_str());
  return ok;
}

}  // namespace xhmap::health
