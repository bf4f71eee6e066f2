#include "services/common/program/progress.h"

#include <unistd.h>

#include <algorithm>

namespace xhmap::program {

namespace {

constexpr int kBarWidth = 30;
constexpr char kBarInk[] = "##############################";
static_assert(sizeof(kBarInk) == kBarWidth + 1, "one mark per bar column");

}  // namespace

Progress::Progress(std::FILE* out, bool terminal, std::size_t total, std::size_t line_every)
    : out_(out),
      terminal_(terminal),
      total_(total),
      line_every_(std::max<std::size_t>(1, line_every)) {}

Progress Progress::OnStandardError(std::size_t total, std::size_t line_every) {
  return Progress(stderr, ::isatty(::fileno(stderr)) == 1, total, line_every);
}

void Progress::Update(std::size_t done) {
  done_ = done;
  if (terminal_) {
    if (total_ > 0) {
      const int filled = static_cast<int>(kBarWidth * std::min(done, total_) / total_);
      std::fprintf(out_, "\r[%.*s%*s] %zu/%zu frames", filled, kBarInk, kBarWidth - filled, "",
                   done, total_);
    } else {
      std::fprintf(out_, "\r%zu frames", done);
    }
    open_line_ = true;
    if (total_ > 0 && done >= total_) Finish();
  } else if (done % line_every_ == 0 || (total_ > 0 && done == total_)) {
    if (total_ > 0) {
      std::fprintf(out_, "%zu/%zu frames\n", done, total_);
    } else {
      std::fprintf(out_, "%zu frames\n", done);
    }
  }
  std::fflush(out_);
}

void Progress::Finish() {
  if (!open_line_) return;
  std::fputc('\n', out_);
  std::fflush(out_);
  open_line_ = false;
}

}  // namespace xhmap::program
