// base/read-limits.h -- one limit on what a reader allocates from a header.
//
// A file's header (a Kaldi matrix's rows and columns, a component's
// dimensions, a WAV's sample count, a PNG's width and height) says how much
// to allocate before the data is read.  A corrupt or hostile header can ask
// for terabytes, or overflow int32 arithmetic.  Every reader checks the
// element count it is about to allocate with CheckReadSize() first, so all
// readers share one limit and one kind of error message.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BASE_READ_LIMITS_H_
#define LIPKIT_BASE_READ_LIMITS_H_

#include <initializer_list>
#include <string>

#include "base/types.h"

namespace lipkit {

/// The default limit: 2^31 - 1 elements (Kaldi indexes matrices with int32,
/// so it cannot have written more; 8 GiB of floats).
constexpr int64 kDefaultMaxReadElements = 2147483647;

/// The most elements one object read from a file may have.  The default,
/// kDefaultMaxReadElements, can be lowered with the environment variable
/// LIPKIT_MAX_READ_ELEMENTS (an integer from 1 to the default), read once.
/// It is never higher, so that every count that passes fits int32.
int64 MaxReadElements();

/// For tests: sets the limit (1 .. default), or restores the default.
void SetMaxReadElements(int64 n);

/// Checks that an object of d1 x d2 (x d3) elements may be allocated: every
/// dimension >= 0 and the product (computed without overflow) at most
/// MaxReadElements().  Otherwise throws lipkit::Error:
///   "Reading <what>: impossible dimensions 1000000 x 1000000 (1000000000000
///    elements, more than the limit of 2147483647; corrupt header? ...)".
/// Returns the product.
int64 CheckReadSize(const std::string &what, std::initializer_list<int64> dims);
inline int64 CheckReadSize(const std::string &what, int64 d1) {
  return CheckReadSize(what, {d1});
}
inline int64 CheckReadSize(const std::string &what, int64 d1, int64 d2) {
  return CheckReadSize(what, {d1, d2});
}
inline int64 CheckReadSize(const std::string &what, int64 d1, int64 d2,
                           int64 d3) {
  return CheckReadSize(what, {d1, d2, d3});
}

}  // namespace lipkit

#endif  // LIPKIT_BASE_READ_LIMITS_H_
