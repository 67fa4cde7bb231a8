// util/io-funcs.h -- Kaldi's low-level binary/text encodings of basic types,
// tokens and integer vectors.  Every function throws lipkit::Error (naming
// what was expected and what was found) when it cannot read.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_IO_FUNCS_H_
#define LIPKIT_UTIL_IO_FUNCS_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"

namespace lipkit {

/// Binary: one byte holding sizeof(T), then the raw bytes.  Text: the value
/// followed by a space.  Defined for int8..uint64, float, double and bool
/// (bool is 'T'/'F', no size byte, as in Kaldi).
template <class T>
void WriteBasicType(std::ostream &os, bool binary, T t);
/// Reads what WriteBasicType writes; in binary mode a float may be read as
/// a double and vice versa, as Kaldi allows.
template <class T>
void ReadBasicType(std::istream &is, bool binary, T *t);

/// Writes a token (no whitespace) followed by a space.
void WriteToken(std::ostream &os, bool binary, const std::string &token);
/// Reads a whitespace-delimited token and consumes one following space.
void ReadToken(std::istream &is, bool binary, std::string *token);
/// Reads a token and throws if it is not `expected`.
void ExpectToken(std::istream &is, bool binary, const std::string &expected);
/// Peeks at the next token without consuming it (skips whitespace in text).
/// Returns "" at end of stream.
std::string PeekToken(std::istream &is, bool binary);
/// Next non-space character (text) or next byte (binary), not consumed;
/// -1 at end of stream.
int Peek(std::istream &is, bool binary);

/// Kaldi's integer-vector encoding.  Binary: size byte, int32 length, raw
/// data.  Text: "[ 1 2 3 ]\n".
template <class T>
void WriteIntegerVector(std::ostream &os, bool binary, const std::vector<T> &v);
template <class T>
void ReadIntegerVector(std::istream &is, bool binary, std::vector<T> *v);

/// Writes the binary-mode header "\0B" if binary, and sets text precision
/// to 7 digits as Kaldi does.
void InitKaldiOutputStream(std::ostream &os, bool binary);
/// Consumes "\0B" if present and sets *binary accordingly.
void InitKaldiInputStream(std::istream &is, bool *binary);

/// A short printable description of the bytes at the stream's read position
/// (for error messages).
std::string DescribeNextBytes(std::istream &is);

}  // namespace lipkit

#endif  // LIPKIT_UTIL_IO_FUNCS_H_
