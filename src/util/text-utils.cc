// util/text-utils.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/text-utils.h"

#include <utility>

#include <sstream>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <limits>

#include "base/log.h"

namespace lipkit {

namespace {
const char *kWhite = " \t\r\n\v\f";
}

void Trim(std::string *str) {
  size_t first = str->find_first_not_of(kWhite);
  if (first == std::string::npos) {
    str->clear();
    return;
  }
  size_t last = str->find_last_not_of(kWhite);
  *str = str->substr(first, last - first + 1);
}

void SplitStringToVector(const std::string &full, const char *delim,
                         bool omit_empty, std::vector<std::string> *out) {
  out->clear();
  size_t start = 0, end = full.size();
  while (start <= end) {
    size_t found = full.find_first_of(delim, start);
    if (found == std::string::npos) found = end;
    std::string field = full.substr(start, found - start);
    if (!omit_empty || !field.empty()) out->push_back(field);
    start = found + 1;
  }
}

template <class Int>
bool ConvertStringToInteger(const std::string &str, Int *out) {
  static_assert(std::is_integral<Int>::value, "integer type needed");
  std::string s = str;
  Trim(&s);
  if (s.empty()) return false;
  const char *begin = s.c_str();
  char *end = nullptr;
  errno = 0;
  if (std::is_signed<Int>::value) {
    long long v = std::strtoll(begin, &end, 10);
    if (errno != 0 || *end != '\0' || v < std::numeric_limits<Int>::min() ||
        v > std::numeric_limits<Int>::max())
      return false;
    *out = static_cast<Int>(v);
  } else {
    if (s[0] == '-') return false;
    unsigned long long v = std::strtoull(begin, &end, 10);
    if (errno != 0 || *end != '\0' || v > std::numeric_limits<Int>::max())
      return false;
    *out = static_cast<Int>(v);
  }
  return true;
}

template <class Real>
bool ConvertStringToReal(const std::string &str, Real *out) {
  std::string s = str;
  Trim(&s);
  if (s.empty()) return false;
  const char *begin = s.c_str();
  char *end = nullptr;
  errno = 0;
  double v = std::strtod(begin, &end);
  if (*end != '\0') return false;
  if (errno == ERANGE && std::isinf(v)) {
    // Overflowing the double range is an error; underflow to 0 is fine.
    return false;
  }
  *out = static_cast<Real>(v);
  return true;
}

template bool ConvertStringToInteger(const std::string &, int32 *);
template bool ConvertStringToInteger(const std::string &, uint32 *);
template bool ConvertStringToInteger(const std::string &, int64 *);
template bool ConvertStringToInteger(const std::string &, uint64 *);
template bool ConvertStringToInteger(const std::string &, int16 *);
template bool ConvertStringToInteger(const std::string &, uint8 *);
template bool ConvertStringToInteger(const std::string &, uint16 *);
template bool ConvertStringToReal(const std::string &, float *);
template bool ConvertStringToReal(const std::string &, double *);

bool IsToken(const std::string &str) {
  if (str.empty()) return false;
  for (unsigned char c : str)
    if (std::isspace(c) || !std::isprint(c)) return false;
  return true;
}

void SplitFirstToken(const std::string &line, std::string *first,
                     std::string *rest) {
  size_t start = line.find_first_not_of(kWhite);
  if (start == std::string::npos) {
    first->clear();
    rest->clear();
    return;
  }
  size_t end = line.find_first_of(kWhite, start);
  if (end == std::string::npos) {
    *first = line.substr(start);
    rest->clear();
    return;
  }
  *first = line.substr(start, end - start);
  size_t rstart = line.find_first_not_of(kWhite, end);
  if (rstart == std::string::npos) {
    rest->clear();
  } else {
    *rest = line.substr(rstart);
    size_t rlast = rest->find_last_not_of(kWhite);
    rest->erase(rlast + 1);
  }
}

std::vector<int32> ParseIndexList(const std::string &spec, const std::string &what) {
  auto index = [&](const std::string &s) {
    int32 v = -1;
    if (!ConvertStringToInteger(s, &v) || v < 0)
      LK_ERR << "Bad " << what << " '" << spec << "' (expected 0-based indices such as 0,2,5:7)";
    return v;
  };
  std::vector<int32> out;
  if (spec.empty()) return out;
  std::vector<std::string> items;
  SplitStringToVector(spec, ",", false, &items);
  for (const std::string &item : items) {
    size_t colon = item.find(':');
    int32 a = index(item.substr(0, colon)), b = a;
    if (colon != std::string::npos) b = index(item.substr(colon + 1));
    if (a > b) LK_ERR << "Bad range " << item << " in '" << spec << "'";
    for (int32 i = a; i <= b; ++i) out.push_back(i);
  }
  return out;
}

std::vector<ContentLine> ContentLines(const std::string &text) {
  std::vector<ContentLine> out;
  std::istringstream is(text);
  std::string line;
  int32 line_no = 0;
  while (std::getline(is, line)) {
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    Trim(&line);
    if (line.empty()) continue;
    ContentLine c;
    c.line_no = line_no;
    c.text = line;
    SplitStringToVector(line, " \t\r", true, &c.fields);
    out.push_back(std::move(c));
  }
  return out;
}

bool SplitStringToIntegers(const std::string &full, const char *delim,
                           bool omit_empty, std::vector<int32> *out) {
  std::vector<std::string> fields;
  SplitStringToVector(full, delim, omit_empty, &fields);
  out->clear();
  for (const std::string &f : fields) {
    int32 v = 0;
    if (!ConvertStringToInteger(f, &v)) {
      out->clear();
      return false;
    }
    out->push_back(v);
  }
  return true;
}

}  // namespace lipkit
