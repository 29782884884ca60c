#include "msp/core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace msp {

Progress Progress::for_stderr(bool quiet) { return Progress(!quiet && isatty(STDERR_FILENO) == 1); }

Progress Progress::for_stderr(bool quiet, bool verbose) {
  if (!verbose || quiet) return for_stderr(quiet);
  Progress p(true);
  p.log_ = true;
  p.bars_ = isatty(STDERR_FILENO) == 1;
  return p;
}

Progress::~Progress() { finish(); }

void Progress::start(const std::string& phase, std::size_t total) {
  if (!enabled_) return;
  finish();
  phase_ = phase;
  total_ = total;
  active_ = true;
  last_draw_ = {};
  started_ = std::chrono::steady_clock::now();
  if (log_) std::fprintf(stderr, "%s ...\n", phase_.c_str());
  draw(0);
}

void Progress::update(std::size_t done) {
  if (!enabled_ || !active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done);
}

void Progress::draw(std::size_t done) {
  if (!bars_) return;
  if (total_ > 0) {
    const double f = done >= total_ ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
    const int width = 30;
    const int filled = static_cast<int>(f * width);
    std::fprintf(stderr, "\r%-24s [%.*s%*s] %3d%%", phase_.c_str(), filled, "##############################",
                 width - filled, "", static_cast<int>(f * 100.0));
  } else {
    std::fprintf(stderr, "\r%-24s %zu", phase_.c_str(), done);
  }
  std::fflush(stderr);
}

void Progress::clear() {
  if (bars_) std::fprintf(stderr, "\r\033[K");
}

void Progress::finish() {
  if (!enabled_ || !active_) return;
  clear();
  if (log_)
    std::fprintf(stderr, "%s: %.3f s\n", phase_.c_str(),
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  std::fflush(stderr);
  active_ = false;
}

void Progress::line(const std::string& text) {
  if (!enabled_) return;
  if (active_) clear();
  std::fprintf(stderr, "%s\n", text.c_str());
  if (active_) draw(0);
  std::fflush(stderr);
}

}  // namespace msp
