#ifndef XHMAP_PROGRAM_PROGRESS_H_
#define XHMAP_PROGRAM_PROGRESS_H_

#include <cstddef>
#include <cstdio>

namespace xhmap::program {

// Progress of a program that works through frames, on standard error. On a
// terminal a bar redrawn in place; otherwise (a log file, a pipe) one line
// every 'line_every' frames and one at the end, so logs stay readable.
class Progress {
 public:
  // 'total' 0: unknown (the bar then shows the count only).
  Progress(std::FILE* out, bool terminal, std::size_t total, std::size_t line_every);
  // Progress on stderr, drawn as a bar when stderr is a terminal.
  static Progress OnStandardError(std::size_t total, std::size_t line_every);

  // 'done' frames of 'total' are through.
  void Update(std::size_t done);
  // Ends the bar's line (nothing when no bar was drawn or it is ended).
  void Finish();

 private:
  std::FILE* out_;
  bool terminal_;
  std::size_t total_;
  std::size_t line_every_;
  std::size_t done_ = 0;
  bool open_line_ = false;
};

}  // namespace xhmap::program

#endif  // XHMAP_PROGRAM_PROGRESS_H_
