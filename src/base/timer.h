// base/timer.h -- wall-clock timer and progress reporting.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BASE_TIMER_H_
#define LIPKIT_BASE_TIMER_H_

#include <chrono>
#include <string>

#include "base/types.h"

namespace lipkit {

/// Wall-clock timer, started at construction.
class Timer {
 public:
  Timer() { Reset(); }
  void Reset() { start_ = std::chrono::steady_clock::now(); }
  /// Seconds since construction or the last Reset().
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Logs "done/total <unit>, rate/s, elapsed, ETA" at most every
/// `interval_sec` seconds.  Used by every long-running binary.
class ProgressLogger {
 public:
  ProgressLogger(const std::string &what, int64 total,
                 double interval_sec = 5.0)
      : what_(what), total_(total), interval_(interval_sec) {}
  /// Call with the number done so far; logs when the interval has passed.
  void Update(int64 done);
  /// Logs the final line unconditionally.
  void Finish(int64 done);
  /// The text of a progress line (exposed for tests).
  static std::string Describe(const std::string &what, int64 done,
                              int64 total, double elapsed);

 private:
  std::string what_;
  int64 total_;
  double interval_;
  double last_ = 0.0;
  Timer timer_;
};

}  // namespace lipkit

#endif  // LIPKIT_BASE_TIMER_H_
