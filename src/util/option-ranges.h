// util/option-ranges.h -- range checks for options structs' Validate().
//
// Each options struct states the range of every numeric option in its
// Validate(), through these two functions, so that every program rejects a
// value outside it (NaN and infinity included: a float option must be
// finite) with the same kind of message, naming the option and the range:
//   "--num-mel-bins=100000000 is out of range: expected an integer in
//    [3, 4096]"
//   "--dither=nan is out of range: expected a finite number in [0, 32768]"
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_OPTION_RANGES_H_
#define LIPKIT_UTIL_OPTION_RANGES_H_

#include <string>

#include "base/types.h"

namespace lipkit {

/// Throws lipkit::Error unless value is finite and lo <= value <= hi.
/// `option` is the name without dashes ("frame-length").
void CheckRealOption(const std::string &option, double value, double lo,
                     double hi);

/// Throws lipkit::Error unless lo <= value <= hi.
void CheckIntOption(const std::string &option, int64 value, int64 lo,
                    int64 hi);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_OPTION_RANGES_H_
