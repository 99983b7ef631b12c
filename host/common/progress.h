// Progress and timing for long work. Progress goes to stderr (never stdout,
// which carries --json), only when enabled.
#pragma once

#include <chrono>
#include <string>

namespace meshwave {

// Enables or disables progress lines on stderr (the CLI turns it on unless
// --quiet; tests leave it off).
void set_progress_enabled(bool enabled);
bool progress_enabled();

// Prints "meshwave: <stage>: <message>" on stderr when progress is enabled.
void progress(const std::string& stage, const std::string& message);

// Wall-clock stopwatch in milliseconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace meshwave
