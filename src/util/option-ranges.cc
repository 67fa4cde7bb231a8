// util/option-ranges.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/option-ranges.h"

#include <cmath>
#include <sstream>

#include "base/log.h"

namespace lipkit {

namespace {
std::string Number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.precision(10);
  os << x;
  return os.str();
}
}  // namespace

void CheckRealOption(const std::string &option, double value, double lo,
                     double hi) {
  if (!std::isfinite(value) || value < lo || value > hi)
    LK_ERR << "--" << option << "=" << Number(value)
           << " is out of range: expected a finite number in [" << Number(lo)
           << ", " << Number(hi) << "]";
}

void CheckIntOption(const std::string &option, int64 value, int64 lo,
                    int64 hi) {
  if (value < lo || value > hi)
    LK_ERR << "--" << option << "=" << value
           << " is out of range: expected an integer in [" << lo << ", " << hi
           << "]";
}

}  // namespace lipkit
