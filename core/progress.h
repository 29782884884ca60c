#pragma once
//! Progress on stderr for long operations. It draws only when stderr is a terminal and the
//! user did not ask for --quiet; otherwise every call is a no-op, so algorithms can report
//! unconditionally through a `Progress*` (nullptr is allowed everywhere and means silent).
#include <chrono>
#include <cstddef>
#include <string>

namespace msp {

class Progress {
 public:
  //! \param enabled draw at all; use Progress::for_stderr to decide from the terminal.
  explicit Progress(bool enabled) : enabled_(enabled) {}
  //! Enabled iff stderr is a terminal and quiet is false.
  static Progress for_stderr(bool quiet);
  //! verbose (and not quiet): enabled also when stderr is not a terminal, and every phase is
  //! logged as a line with its duration (bars are drawn on a terminal only).
  static Progress for_stderr(bool quiet, bool verbose);
  ~Progress();

  bool enabled() const { return enabled_; }
  //! Begin a phase; total = 0 means the amount of work is unknown (a counter is shown).
  void start(const std::string& phase, std::size_t total = 0);
  //! Report work done in the current phase; redraws at most ~10 times a second.
  void update(std::size_t done);
  //! End the current phase (clears the bar).
  void finish();
  //! Print a whole line above the bar (e.g. one line per Newton iteration).
  void line(const std::string& text);

 private:
  void draw(std::size_t done);
  void clear();
  bool enabled_ = false;
  bool active_ = false;
  bool log_ = false;  //!< a line per phase (--verbose)
  bool bars_ = true;  //!< draw bars (stderr is a terminal)
  std::string phase_;
  std::chrono::steady_clock::time_point started_{};
  std::size_t total_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace msp
