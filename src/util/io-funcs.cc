// util/io-funcs.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "util/io-funcs.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "base/log.h"
#include "base/read-limits.h"
#include "util/text-utils.h"

namespace lipkit {

std::string DescribeNextBytes(std::istream &is) {
  if (!is.good()) return is.eof() ? "end of file" : "a stream error";
  std::ostringstream os;
  std::streambuf *sb = is.rdbuf();
  int c = sb->sgetc();
  if (c == std::char_traits<char>::eof()) return "end of file";
  unsigned char uc = static_cast<unsigned char>(c);
  if (std::isprint(uc) && uc != ' ')
    os << "'" << static_cast<char>(uc) << "'";
  else
    os << "byte 0x" << std::hex << static_cast<int>(uc);
  return os.str();
}

namespace {

// Skips whitespace in text mode.
void SkipWhite(std::istream &is) {
  std::streambuf *sb = is.rdbuf();
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof()) {
      is.setstate(std::ios::eofbit);
      return;
    }
    if (!std::isspace(static_cast<unsigned char>(c))) return;
    sb->sbumpc();
  }
}

// Reads a whitespace-delimited word in text mode ("" at end of stream).
std::string ReadWord(std::istream &is) {
  SkipWhite(is);
  std::string out;
  std::streambuf *sb = is.rdbuf();
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof() ||
        std::isspace(static_cast<unsigned char>(c)))
      break;
    out.push_back(static_cast<char>(c));
    sb->sbumpc();
  }
  return out;
}

template <class T>
const char *TypeName() {
  if (std::is_same<T, float>::value) return "float";
  if (std::is_same<T, double>::value) return "double";
  if (std::is_same<T, bool>::value) return "bool";
  if (std::is_signed<T>::value) return "signed integer";
  return "unsigned integer";
}

}  // namespace

template <class T>
void WriteBasicType(std::ostream &os, bool binary, T t) {
  if (binary) {
    char len = static_cast<char>(sizeof(t));
    os.put(len);
    os.write(reinterpret_cast<const char *>(&t), sizeof(t));
  } else {
    os << t << " ";
  }
}

template <>
void WriteBasicType<bool>(std::ostream &os, bool binary, bool b) {
  os << (b ? "T" : "F");
  if (!binary) os << " ";
}

template <class T>
void ReadBasicType(std::istream &is, bool binary, T *t) {
  static_assert(std::is_arithmetic<T>::value, "basic type");
  if (binary) {
    int len_c = is.get();
    if (len_c == -1)
      LK_ERR << "Reading " << TypeName<T>() << ": unexpected end of file";
    if (std::is_floating_point<T>::value && (len_c == 4 || len_c == 8) &&
        static_cast<size_t>(len_c) != sizeof(T)) {
      if (len_c == 4) {
        float f;
        is.read(reinterpret_cast<char *>(&f), 4);
        *t = static_cast<T>(f);
      } else {
        double d;
        is.read(reinterpret_cast<char *>(&d), 8);
        *t = static_cast<T>(d);
      }
    } else {
      if (static_cast<size_t>(len_c) != sizeof(T))
        LK_ERR << "Reading " << TypeName<T>() << ": expected size byte "
               << sizeof(T) << ", got " << len_c;
      is.read(reinterpret_cast<char *>(t), sizeof(T));
    }
    if (is.fail())
      LK_ERR << "Reading " << TypeName<T>() << ": unexpected end of file";
  } else {
    std::string word = ReadWord(is);
    bool ok;
    if constexpr (std::is_floating_point<T>::value) {
      ok = ConvertStringToReal(word, t);
    } else {
      ok = ConvertStringToInteger(word, t);
    }
    if (!ok)
      LK_ERR << "Reading " << TypeName<T>() << ": got '" << word << "'"
             << (word.empty() ? " (end of file)" : "");
  }
}

template <>
void ReadBasicType<bool>(std::istream &is, bool binary, bool *b) {
  if (!binary) SkipWhite(is);
  int c = is.peek();
  if (c == 'T') {
    *b = true;
    is.get();
  } else if (c == 'F') {
    *b = false;
    is.get();
  } else {
    LK_ERR << "Reading bool: expected 'T' or 'F', got " << DescribeNextBytes(is);
  }
  if (!binary && is.peek() == ' ') is.get();
}

#define LK_INSTANTIATE_BASIC(T)                                 \
  template void WriteBasicType<T>(std::ostream &, bool, T);     \
  template void ReadBasicType<T>(std::istream &, bool, T *);
LK_INSTANTIATE_BASIC(int16)
LK_INSTANTIATE_BASIC(uint16)
LK_INSTANTIATE_BASIC(int32)
LK_INSTANTIATE_BASIC(uint32)
LK_INSTANTIATE_BASIC(int64)
LK_INSTANTIATE_BASIC(uint64)
LK_INSTANTIATE_BASIC(float)
LK_INSTANTIATE_BASIC(double)
#undef LK_INSTANTIATE_BASIC

void WriteToken(std::ostream &os, bool binary, const std::string &token) {
  (void)binary;
  if (!IsToken(token)) LK_ERR << "Invalid token '" << token << "'";
  os << token << ' ';
}

void ReadToken(std::istream &is, bool binary, std::string *token) {
  if (!binary) SkipWhite(is);
  std::streambuf *sb = is.rdbuf();
  token->clear();
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof()) {
      is.setstate(std::ios::eofbit);
      break;
    }
    if (std::isspace(static_cast<unsigned char>(c))) break;
    token->push_back(static_cast<char>(c));
    sb->sbumpc();
  }
  if (token->empty())
    LK_ERR << "Expected a token, got " << DescribeNextBytes(is);
  int c = sb->sgetc();
  if (c == ' ' || (!binary && c == '\t')) sb->sbumpc();
}

void ExpectToken(std::istream &is, bool binary, const std::string &expected) {
  std::string got;
  try {
    ReadToken(is, binary, &got);
  } catch (const Error &) {
    LK_ERR << "Expected token '" << expected << "', got "
           << DescribeNextBytes(is);
  }
  if (got != expected)
    LK_ERR << "Expected token '" << expected << "', got '" << got << "'";
}

std::string PeekToken(std::istream &is, bool binary) {
  if (!binary) SkipWhite(is);
  // Tokens are short; read them char by char and put them back.
  std::streambuf *sb = is.rdbuf();
  std::string token;
  while (token.size() < 64) {
    int c = sb->sbumpc();
    if (c == std::char_traits<char>::eof()) break;
    if (std::isspace(static_cast<unsigned char>(c))) {
      sb->sungetc();
      break;
    }
    token.push_back(static_cast<char>(c));
  }
  for (size_t i = token.size(); i > 0; --i) {
    if (sb->sputbackc(token[i - 1]) == std::char_traits<char>::eof())
      LK_ERR << "PeekToken: cannot put back '" << token << "'";
  }
  return token;
}

int Peek(std::istream &is, bool binary) {
  if (!binary) SkipWhite(is);
  return is.rdbuf()->sgetc();
}

template <class T>
void WriteIntegerVector(std::ostream &os, bool binary,
                        const std::vector<T> &v) {
  static_assert(std::is_integral<T>::value, "integer vector");
  if (binary) {
    char sz = sizeof(T);
    os.write(&sz, 1);
    int32 n = static_cast<int32>(v.size());
    os.write(reinterpret_cast<const char *>(&n), sizeof(n));
    if (n != 0)
      os.write(reinterpret_cast<const char *>(v.data()), sizeof(T) * n);
  } else {
    os << "[ ";
    for (const T &x : v) os << static_cast<int64>(x) << " ";
    os << "]\n";
  }
}

template <class T>
void ReadIntegerVector(std::istream &is, bool binary, std::vector<T> *v) {
  if (binary) {
    int sz = is.get();
    if (sz == -1) LK_ERR << "Reading integer vector: unexpected end of file";
    if (sz != static_cast<int>(sizeof(T)))
      LK_ERR << "Reading integer vector: expected element size " << sizeof(T)
             << ", got " << sz;
    int32 n;
    is.read(reinterpret_cast<char *>(&n), sizeof(n));
    if (is.fail()) LK_ERR << "Reading integer vector: unexpected end of file";
    if (n < 0) LK_ERR << "Reading integer vector: impossible length " << n;
    CheckReadSize("integer vector", n);
    // Read in chunks, so that a corrupt length cannot make us allocate and
    // zero gigabytes before the end of the file shows it is wrong.
    const int32 kChunk = 1 << 20;
    v->clear();
    for (int32 done = 0; done < n;) {
      int32 m = std::min(kChunk, n - done);
      v->resize(static_cast<size_t>(done) + m);
      is.read(reinterpret_cast<char *>(v->data() + done), sizeof(T) * m);
      if (is.fail())
        LK_ERR << "Reading integer vector of length " << n
               << ": truncated (unexpected end of file)";
      done += m;
    }
  } else {
    std::string word = ReadWord(is);
    if (word != "[")
      LK_ERR << "Reading integer vector: expected '[', got '" << word << "'";
    v->clear();
    while (true) {
      word = ReadWord(is);
      if (word == "]") break;
      if (word.empty())
        LK_ERR << "Reading integer vector: unexpected end of file before ']'";
      T x;
      if (!ConvertStringToInteger(word, &x))
        LK_ERR << "Reading integer vector: bad integer '" << word << "'";
      v->push_back(x);
    }
  }
}

template void WriteIntegerVector(std::ostream &, bool,
                                 const std::vector<int32> &);
template void ReadIntegerVector(std::istream &, bool, std::vector<int32> *);
template void WriteIntegerVector(std::ostream &, bool,
                                 const std::vector<uint16> &);
template void ReadIntegerVector(std::istream &, bool, std::vector<uint16> *);

void InitKaldiOutputStream(std::ostream &os, bool binary) {
  if (binary) {
    os.put('\0');
    os.put('B');
  }
  if (os.precision() < 7) os.precision(7);
}

void InitKaldiInputStream(std::istream &is, bool *binary) {
  if (is.peek() == '\0') {
    is.get();
    if (is.peek() != 'B')
      LK_ERR << "Expected binary header \"\\0B\", got '\\0' followed by "
             << DescribeNextBytes(is);
    is.get();
    *binary = true;
  } else {
    *binary = false;
  }
}

}  // namespace lipkit
