// util/kaldi-holder.h -- Holders: how one table object is read and written.
//
// A Holder wraps one object type for the table readers and writers:
//   typedef ... T;
//   static void Write(std::ostream &os, bool binary, const T &t);
//       writes the "\0B" header in binary mode, then the object.
//   void Read(std::istream &is);
//       reads the header and the object; throws lipkit::Error on bad input.
//   const T &Value() const;  T &Value();
//   static bool ExtractRange(const T &in, const std::string &range, T *out);
//       "[r1:r2]" or "[r1:r2,c1:c2]" row/column ranges (matrices only).
// The encodings are Kaldi's, byte for byte.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_UTIL_KALDI_HOLDER_H_
#define LIPKIT_UTIL_KALDI_HOLDER_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "base/log.h"
#include "base/types.h"
#include "util/io-funcs.h"

namespace lipkit {

namespace internal {
/// After a text-mode object: consumes trailing spaces and one newline;
/// throws if anything else follows on the line.
void ConsumeLineEnd(std::istream &is, const char *what);
/// Text mode: reads the rest of the current line (without the newline).
std::string ReadRestOfLine(std::istream &is);
}  // namespace internal

/// Base for holders of types with no range support.
template <class Type>
class HolderBase {
 public:
  typedef Type T;
  const T &Value() const { return t_; }
  T &Value() { return t_; }
  static bool ExtractRange(const T &, const std::string &range, T *) {
    LK_ERR << "Range specifier " << range
           << " is only allowed for matrices";
    return false;
  }

 protected:
  T t_{};
};

/// int32, float, double, bool: "key 5 \n" in text, size byte + raw in binary.
template <class BasicType>
class BasicHolder : public HolderBase<BasicType> {
 public:
  typedef BasicType T;
  static void Write(std::ostream &os, bool binary, const T &t) {
    InitKaldiOutputStream(os, binary);
    WriteBasicType(os, binary, t);
    if (!binary) os << '\n';
  }
  void Read(std::istream &is) {
    bool binary;
    InitKaldiInputStream(is, &binary);
    ReadBasicType(is, binary, &this->t_);
    if (!binary) internal::ConsumeLineEnd(is, "basic type");
  }
};

/// Vector of a basic type (Kaldi's Int32VectorHolder): text "key 1 2 3 \n",
/// binary: int32 count then each element as a basic type.
template <class BasicType>
class BasicVectorHolder : public HolderBase<std::vector<BasicType>> {
 public:
  typedef std::vector<BasicType> T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

/// Vector of vectors (e.g. lists of phone sequences): text "1 2 ; 3 ; \n".
template <class BasicType>
class BasicVectorVectorHolder
    : public HolderBase<std::vector<std::vector<BasicType>>> {
 public:
  typedef std::vector<std::vector<BasicType>> T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

/// A single token (no whitespace): "key token\n".
class TokenHolder : public HolderBase<std::string> {
 public:
  typedef std::string T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

/// A whitespace-separated list of tokens on one line ("text" files).
class TokenVectorHolder : public HolderBase<std::vector<std::string>> {
 public:
  typedef std::vector<std::string> T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

/// The rest of the line after the key, verbatim (text only), e.g. a
/// wav.scp command or a segments entry.
class LineHolder : public HolderBase<std::string> {
 public:
  typedef std::string T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

extern template class BasicVectorHolder<int32>;
extern template class BasicVectorVectorHolder<int32>;

}  // namespace lipkit

#endif  // LIPKIT_UTIL_KALDI_HOLDER_H_
