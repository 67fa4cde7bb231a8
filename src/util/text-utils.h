// util/text-utils.h -- string splitting and number parsing.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_TEXT_UTILS_H_
#define LIPKIT_UTIL_TEXT_UTILS_H_

#include <string>
#include <type_traits>
#include <vector>

#include "base/types.h"

namespace lipkit {

/// Removes leading and trailing whitespace (space, tab, \r, \n).
void Trim(std::string *str);

/// Splits on any character in `delim`; drops empty fields if omit_empty.
void SplitStringToVector(const std::string &full, const char *delim,
                         bool omit_empty, std::vector<std::string> *out);

/// Parses a whole string as a decimal integer of type Int; false on any
/// trailing junk or overflow.
template <class Int>
bool ConvertStringToInteger(const std::string &str, Int *out);

/// Parses a whole string as a real number (also "inf", "-inf", "nan").
template <class Real>
bool ConvertStringToReal(const std::string &str, Real *out);

/// True if str is a non-empty printable token with no whitespace
/// (valid as a table key).
bool IsToken(const std::string &str);

/// Splits "key rest-of-line" at the first run of whitespace.
void SplitFirstToken(const std::string &line, std::string *first,
                     std::string *rest);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_TEXT_UTILS_H_
