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

/// Kaldi's SplitStringToIntegers: splits on `delim` and parses every field
/// as an Int32 (omit_empty: empty fields are dropped).  Returns false, with
/// *out cleared, if a field is not an integer.
bool SplitStringToIntegers(const std::string &full, const char *delim,
                           bool omit_empty, std::vector<int32> *out);

/// Parses a whole string as a real number (also "inf", "-inf", "nan").
template <class Real>
bool ConvertStringToReal(const std::string &str, Real *out);

/// Parses a list of 0-based indices such as "0,2,5:7" ("a:b" is
/// inclusive; "" gives none).  Throws "Bad <what> '<spec>' (expected ...)"
/// on an empty field, a non-number or a negative index, and "Bad range"
/// when a > b.
std::vector<int32> ParseIndexList(const std::string &spec, const std::string &what);

/// True if str is a non-empty printable token with no whitespace
/// (valid as a table key).
bool IsToken(const std::string &str);

/// One line of a text file with '#' comments: its 1-based number, its text
/// without the comment and the surrounding blanks, and its fields (split on
/// blanks).
struct ContentLine {
  int32 line_no = 0;
  std::string text;
  std::vector<std::string> fields;
};

/// The lines of `text` that are not empty once comments and blanks are
/// gone, in order.
std::vector<ContentLine> ContentLines(const std::string &text);

/// Splits "key rest-of-line" at the first run of whitespace.
void SplitFirstToken(const std::string &line, std::string *first,
                     std::string *rest);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_TEXT_UTILS_H_
