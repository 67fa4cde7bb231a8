// base/read-limits.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "base/read-limits.h"

#include <cerrno>
#include <cstdlib>
#include <sstream>

#include "base/log.h"

namespace lipkit {

namespace {

int64 g_limit = 0;  // 0: not decided yet

int64 LimitFromEnvironment() {
  const char *s = std::getenv("LIPKIT_MAX_READ_ELEMENTS");
  if (s == nullptr || *s == '\0') return kDefaultMaxReadElements;
  char *end = nullptr;
  errno = 0;
  long long v = std::strtoll(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v <= 0 ||
      v > kDefaultMaxReadElements)
    LK_ERR << "Environment variable LIPKIT_MAX_READ_ELEMENTS='" << s
           << "': expected an integer from 1 to " << kDefaultMaxReadElements;
  return static_cast<int64>(v);
}

}  // namespace

int64 MaxReadElements() {
  if (g_limit == 0) g_limit = LimitFromEnvironment();
  return g_limit;
}

void SetMaxReadElements(int64 n) {
  g_limit = n > 0 && n < kDefaultMaxReadElements ? n : kDefaultMaxReadElements;
}

int64 CheckReadSize(const std::string &what,
                    std::initializer_list<int64> dims) {
  const int64 limit = MaxReadElements();
  std::ostringstream desc;
  bool first = true, negative = false;
  for (int64 d : dims) {
    desc << (first ? "" : " x ") << d;
    first = false;
    if (d < 0) negative = true;
  }
  if (negative)
    LK_ERR << "Reading " << what << ": impossible dimensions " << desc.str()
           << " (negative; corrupt header?)";
  // The product, computed only while it stays within the limit, so that it
  // cannot overflow.
  int64 n = 1;
  bool over = false;
  for (int64 d : dims) {
    if (d == 0) return 0;
    if (!over && n > limit / d) over = true;
    if (!over) n *= d;
  }
  if (over) {
    long double p = 1;
    for (int64 d : dims) p *= d;
    std::ostringstream count;
    if (p < 9e18L) {
      count << static_cast<int64>(p);  // exact
    } else {
      count.precision(3);
      count << static_cast<double>(p);
    }
    LK_ERR << "Reading " << what << ": impossible dimensions " << desc.str()
           << " (" << count.str() << " elements, more than the limit of "
           << limit << "; corrupt header? LIPKIT_MAX_READ_ELEMENTS sets the "
           << "limit)";
  }
  return n;
}

}  // namespace lipkit
