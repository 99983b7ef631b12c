// Progress and timing for long work. Progress goes to stderr (never stdout,
// which carries --json), only when enabled.
#pragma once

#include <chrono>
#include <string>
#include <utility>

namespace meshwave {

// Enables or disables progress lines on stderr (the CLI turns it on unless
// --quiet; tests leave it off).
void set_progress_enabled(bool enabled);
bool progress_enabled();

// Prints "meshwave: <stage>: <message>" on stderr when progress is enabled.
void progress(const std::string& stage, const std::string& message);

// With MESHWAVE_TRACE set in the environment, prints "meshwave: trace: <ms> <what>" on
// stderr: the wall time since the process started (since this library was loaded), for
// finding where a command's time goes (docs/BENCHMARKS.md, "Large assets"). Independent
// of --quiet; costs one branch when the variable is unset.
void trace(const char* what);

// The progress of one long step, for steps that may take seconds (issue 22: a
// million-vertex asset). Silent for its first second; then, at most once a
// second, "meshwave: <stage>: <what> 42 % (310000 <unit>/s)" while update()
// is called, and one closing line when the step ran past its first second.
// `done` and `total` count units of work (collapses, ...), and an empty `unit`
// leaves the rate out (a solver's share is its residual's progress on a log
// scale, not a count); the share shown never goes down. update() is cheap enough for every iteration of a
// loop: it reads the clock only every `check_every` calls.
class ProgressMeter {
 public:
  ProgressMeter(std::string stage, std::string what, double total, std::string unit,
                unsigned check_every = 1024);
  ~ProgressMeter();
  ProgressMeter(const ProgressMeter&) = delete;
  ProgressMeter& operator=(const ProgressMeter&) = delete;
  void update(double done) {
    if (!enabled_ || ++calls_ < check_every_) return;
    calls_ = 0;
    report(done, false);
  }
  // The closing line (also written by the destructor when not called).
  void finish(double done);

 private:
  void report(double done, bool last);
  std::string stage_, what_, unit_;
  double total_;
  unsigned check_every_, calls_ = 0;
  bool enabled_, finished_ = false;
  double shown_share_ = 0, last_done_ = 0;
  std::chrono::steady_clock::time_point start_, last_line_;
  bool printed_ = false;
};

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
