// base/timer.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "base/timer.h"

#include <cstdio>

#include "base/log.h"

namespace lipkit {

std::string ProgressLogger::Describe(const std::string &what, int64 done,
                                     int64 total, double elapsed) {
  char buf[256];
  double rate = elapsed > 0 ? done / elapsed : 0.0;
  if (total > 0) {
    double left = rate > 0 ? (total - done) / rate : 0.0;
    std::snprintf(buf, sizeof(buf),
                  "%lld/%lld %s (%.1f%%), %.1f/s, elapsed %.1fs, ETA %.1fs",
                  static_cast<long long>(done), static_cast<long long>(total),
                  what.c_str(), 100.0 * done / total, rate, elapsed, left);
  } else {
    std::snprintf(buf, sizeof(buf), "%lld %s, %.1f/s, elapsed %.1fs",
                  static_cast<long long>(done), what.c_str(), rate, elapsed);
  }
  return buf;
}

void ProgressLogger::Update(int64 done) {
  double now = timer_.Elapsed();
  if (now - last_ < interval_) return;
  last_ = now;
  LK_LOG << "Progress: " << Describe(what_, done, total_, now);
}

void ProgressLogger::Finish(int64 done) {
  LK_LOG << "Done: " << Describe(what_, done, total_, timer_.Elapsed());
}

}  // namespace lipkit
