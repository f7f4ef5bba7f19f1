// A progress bar for long work (docs/design.md §3): redrawn in place on a terminal, at most ten
// times a second, with the rate and the time left.
#pragma once
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>

namespace smplsynth {

class Progress {
 public:
  // Draws on `out` only when `enabled` (the caller decides: stderr is a TTY and not --quiet).
  // `unit` names what is counted ("triplets").
  Progress(std::ostream& out, bool enabled, std::string unit, std::int64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Adds `count` finished items; redraws when 100 ms have passed since the last drawing.
  void advance(std::int64_t count);
  // Clears the bar (the caller prints its summary line next).
  void finish();
  double elapsed_seconds() const;

 private:
  void draw();
  std::ostream& out_;
  bool enabled_;
  std::string unit_;
  std::int64_t total_;
  std::int64_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

// True when the standard error stream is a terminal.
bool stderr_is_terminal();

}  // namespace smplsynth
