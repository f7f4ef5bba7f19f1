#include "smplsynth/core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ostream>

namespace smplsynth {

Progress::Progress(std::ostream& out, bool enabled, std::string unit, std::int64_t total)
    : out_(out),
      enabled_(enabled),
      unit_(std::move(unit)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() {
  finish();
}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(std::int64_t count) {
  done_ += count;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  draw();
}

void Progress::draw() {
  constexpr int kWidth = 30;
  const double fraction = total_ > 0 ? std::min(1.0, double(done_) / double(total_)) : 1.0;
  const double seconds = elapsed_seconds();
  const double rate = seconds > 0 ? double(done_) / seconds : 0.0;
  const double left = rate > 0 ? double(total_ - done_) / rate : 0.0;
  const int filled = static_cast<int>(fraction * kWidth);
  char line[160];
  std::snprintf(line, sizeof line, "\r[%-*s] %3d%% %lld/%lld %s  %.0f/s  ETA %.0fs ", kWidth,
                std::string(static_cast<std::size_t>(filled), '#').c_str(),
                static_cast<int>(fraction * 100), static_cast<long long>(done_),
                static_cast<long long>(total_), unit_.c_str(), rate, left);
  out_ << line << std::flush;
  drawn_ = true;
}

void Progress::finish() {
  if (!drawn_) return;
  out_ << "\r\033[K" << std::flush;
  drawn_ = false;
}

bool stderr_is_terminal() {
  return isatty(STDERR_FILENO) == 1;
}

}  // namespace smplsynth
