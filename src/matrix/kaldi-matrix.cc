// matrix/kaldi-matrix.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/kaldi-matrix.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <type_traits>
#include <vector>

#include "base/log.h"
#include "base/read-limits.h"
#include "matrix/compressed-matrix.h"
#include "util/io-funcs.h"
#include "util/text-utils.h"

namespace lipkit {

namespace {

template <typename Real>
const char *RealName() {
  return std::is_same<Real, float>::value ? "float" : "double";
}

// Allocates a rows x cols matrix; a corrupt header can ask for more memory
// than there is, which becomes an error naming the sizes.
template <typename M>
void Allocate(int64 rows, int64 cols, const std::string &token, M *m) {
  try {
    m->resize(rows, cols);
  } catch (const std::bad_alloc &) {
    LK_ERR << "Reading " << token << ": cannot allocate " << rows << " x "
           << cols << " (corrupt header?)";
  }
}

template <typename Real>
const char *MatrixToken() {
  return std::is_same<Real, float>::value ? "FM" : "DM";
}

template <typename Real>
const char *VectorToken() {
  return std::is_same<Real, float>::value ? "FV" : "DV";
}

// Reads one int32 dimension (size byte + value), naming what it was for.
int32 ReadDim(std::istream &is, const char *what, const std::string &token) {
  int32 v;
  try {
    ReadBasicType(is, true, &v);
  } catch (const Error &) {
    LK_ERR << "Reading " << token << " " << what
           << ": expected an int32 (size byte 4 and 4 bytes), got "
           << (is.eof() ? std::string("end of file") : DescribeNextBytes(is));
  }
  return v;
}

// The shared limit of base/read-limits.h (larger counts are taken as
// corrupt headers rather than allocated).
void CheckDims(int64 rows, int64 cols, const std::string &token) {
  CheckReadSize(token, rows, cols);
}

// Reads rows*cols raw values of type T in one read() call, so large
// matrices are read at the speed of the stream.  rows < 0 means a vector
// of cols elements (for the error message).
template <typename T>
void ReadRawBlock(std::istream &is, int32 rows, int32 cols,
                  const std::string &token, T *data) {
  const bool vector = rows < 0;
  if (vector) rows = 1;
  std::streamsize bytes =
      static_cast<std::streamsize>(rows) * cols * sizeof(T);
  if (bytes == 0) return;
  is.read(reinterpret_cast<char *>(data), bytes);
  if (is.gcount() != bytes) {
    std::streamsize got = is.gcount();
    std::streamsize row_bytes = static_cast<std::streamsize>(cols) * sizeof(T);
    if (vector)
      LK_ERR << "Reading " << token << ": truncated: expected " << cols << " "
             << RealName<T>() << "s, got end of file after "
             << got / static_cast<std::streamsize>(sizeof(T));
    LK_ERR << "Reading " << token << ": truncated: expected " << rows << "x"
           << cols << " " << RealName<T>() << "s, got end of file after row "
           << (got / row_bytes) << " (" << got << " of " << bytes
           << " data bytes)";
  }
}

// ---- text parsing -------------------------------------------------------

// Skips whitespace including newlines; returns the next char or EOF.
int SkipAllWhite(std::streambuf *sb) {
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof() ||
        !std::isspace(static_cast<unsigned char>(c)))
      return c;
    sb->sbumpc();
  }
}

std::string DescribeChar(int c) {
  if (c == std::char_traits<char>::eof()) return "end of file";
  unsigned char uc = static_cast<unsigned char>(c);
  std::ostringstream os;
  if (std::isprint(uc))
    os << "'" << static_cast<char>(uc) << "'";
  else
    os << "byte 0x" << std::hex << static_cast<int>(uc);
  return os.str();
}

// Reads the characters of one number (up to whitespace, ']' or EOF).
void ReadNumberChars(std::streambuf *sb, std::string *word) {
  word->clear();
  while (true) {
    int c = sb->sgetc();
    if (c == std::char_traits<char>::eof() || c == ']' ||
        std::isspace(static_cast<unsigned char>(c)))
      return;
    word->push_back(static_cast<char>(c));
    sb->sbumpc();
    if (word->size() > 1000) return;  // garbage; reported by the caller
  }
}

// Parses a whole word as Real: strtof for float (no double rounding),
// strtod for double; both accept inf, -inf, infinity and nan.
template <typename Real>
bool ParseReal(const std::string &word, Real *out) {
  if (word.empty()) return false;
  const char *begin = word.c_str();
  char *end = nullptr;
  errno = 0;
  if (std::is_same<Real, float>::value) {
    *out = static_cast<Real>(std::strtof(begin, &end));
  } else {
    *out = static_cast<Real>(std::strtod(begin, &end));
  }
  if (end == begin || *end != '\0') return false;
  // Overflow of a finite literal is an error; underflow to 0 is fine.
  if (errno == ERANGE && std::isinf(*out)) return false;
  return true;
}

// After ']': spaces/tabs, then one "\n" or "\r\n", as Kaldi consumes.
void ConsumeAfterClose(std::streambuf *sb) {
  while (true) {
    int c = sb->sgetc();
    if (c == ' ' || c == '\t') {
      sb->sbumpc();
      continue;
    }
    if (c == '\r') {
      sb->sbumpc();
      if (sb->sgetc() == '\n') sb->sbumpc();
      return;
    }
    if (c == '\n') sb->sbumpc();
    return;
  }
}

template <typename Real>
void ReadTextMatrix(std::istream &is, Matrix<Real> *m) {
  std::streambuf *sb = is.rdbuf();
  int c = SkipAllWhite(sb);
  if (c != '[')
    LK_ERR << "Reading matrix in text mode: expected '[', got "
           << DescribeChar(c);
  sb->sbumpc();
  std::vector<Real> data;
  const int64 limit = MaxReadElements();  // checked as the data arrives
  int64 num_cols = -1, num_rows = 0, cur = 0;
  std::string word;
  // Each newline ends a row; blank lines are ignored.
  auto end_row = [&]() {
    if (cur == 0) return;
    if (num_cols < 0) {
      num_cols = cur;
    } else if (cur != num_cols) {
      LK_ERR << "Reading matrix in text mode: row " << num_rows << " has "
             << cur << " elements, expected " << num_cols
             << " (rows of unequal length)";
    }
    ++num_rows;
    cur = 0;
  };
  while (true) {
    c = sb->sgetc();
    if (c == std::char_traits<char>::eof()) {
      LK_ERR << "Reading matrix in text mode: expected ']' at the end of the "
             << "matrix, got end of file after " << num_rows << " complete rows";
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      sb->sbumpc();
    } else if (c == '\n') {
      sb->sbumpc();
      end_row();
    } else if (c == ']') {
      sb->sbumpc();
      end_row();
      break;
    } else {
      ReadNumberChars(sb, &word);
      Real v;
      if (!ParseReal(word, &v))
        LK_ERR << "Reading matrix in text mode: expected a number or ']' in "
               << "row " << num_rows << ", got '" << word << "'";
      data.push_back(v);
      if (static_cast<int64>(data.size()) > limit)
        CheckReadSize("text matrix", static_cast<int64>(data.size()));
      ++cur;
    }
  }
  ConsumeAfterClose(sb);
  if (num_rows == 0) {
    m->resize(0, 0);
    return;
  }
  CheckDims(num_rows, num_cols, "text matrix");
  m->resize(num_rows, num_cols);
  std::memcpy(m->data(), data.data(), data.size() * sizeof(Real));
}

template <typename Real>
void ReadTextVector(std::istream &is, Vector<Real> *v) {
  std::streambuf *sb = is.rdbuf();
  int c = SkipAllWhite(sb);
  if (c != '[')
    LK_ERR << "Reading vector in text mode: expected '[', got "
           << DescribeChar(c);
  sb->sbumpc();
  std::vector<Real> data;
  const int64 limit = MaxReadElements();  // checked as the data arrives
  std::string word;
  while (true) {
    c = SkipAllWhite(sb);
    if (c == std::char_traits<char>::eof())
      LK_ERR << "Reading vector in text mode: expected ']' at the end of the "
             << "vector, got end of file after " << data.size() << " elements";
    if (c == ']') {
      sb->sbumpc();
      break;
    }
    ReadNumberChars(sb, &word);
    Real x;
    if (!ParseReal(word, &x))
      LK_ERR << "Reading vector in text mode: expected a number or ']' at "
             << "element " << data.size() << ", got '" << word << "'";
    data.push_back(x);
    if (static_cast<int64>(data.size()) > limit)
      CheckReadSize("text vector", static_cast<int64>(data.size()));
  }
  ConsumeAfterClose(sb);
  CheckReadSize("text vector", static_cast<int64>(data.size()));
  v->resize(static_cast<Eigen::Index>(data.size()));
  if (!data.empty())
    std::memcpy(v->data(), data.data(), data.size() * sizeof(Real));
}

}  // namespace

// ---- matrices ------------------------------------------------------------

template <typename Real>
void WriteKaldiMatrix(std::ostream &os, bool binary, const Matrix<Real> &m) {
  // Kaldi has no 0 x N matrices: any empty matrix is written as 0 x 0 so
  // that Kaldi can read it.
  const bool empty = (m.rows() == 0 || m.cols() == 0);
  const int32 rows = empty ? 0 : static_cast<int32>(m.rows());
  const int32 cols = empty ? 0 : static_cast<int32>(m.cols());
  if (binary) {
    WriteToken(os, true, MatrixToken<Real>());
    WriteBasicType(os, true, rows);
    WriteBasicType(os, true, cols);
    if (!empty)
      os.write(reinterpret_cast<const char *>(m.data()),
               static_cast<std::streamsize>(rows) * cols * sizeof(Real));
  } else if (empty) {
    os << " [ ]\n";
  } else {
    os << " [";
    const Real *p = m.data();
    for (int32 r = 0; r < rows; ++r) {
      os << "\n  ";
      for (int32 c = 0; c < cols; ++c) os << *p++ << ' ';
    }
    os << "]\n";
  }
  if (os.fail()) LK_ERR << "Error writing matrix to stream";
}

template <typename Real>
void ReadKaldiMatrix(std::istream &is, bool binary, Matrix<Real> *m) {
  if (!binary) {
    ReadTextMatrix(is, m);
    return;
  }
  std::string token;
  try {
    ReadToken(is, true, &token);
  } catch (const Error &) {
    LK_ERR << "Reading matrix: expected token FM, DM, CM, CM2 or CM3, got "
           << DescribeNextBytes(is);
  }
  if (token == "FM" || token == "DM") {
    int32 rows = ReadDim(is, "number of rows", token);
    int32 cols = ReadDim(is, "number of columns", token);
    CheckDims(rows, cols, token);
    if (rows == 0 || cols == 0) {
      m->resize(0, 0);
      return;
    }
    if (token == MatrixToken<Real>()) {
      Allocate(rows, cols, token, m);
      ReadRawBlock(is, rows, cols, token, m->data());
    } else if (token == "FM") {
      Matrix<float> tmp;
      Allocate(rows, cols, token, &tmp);
      ReadRawBlock(is, rows, cols, token, tmp.data());
      *m = tmp.template cast<Real>();
    } else {
      Matrix<double> tmp;
      Allocate(rows, cols, token, &tmp);
      ReadRawBlock(is, rows, cols, token, tmp.data());
      *m = tmp.template cast<Real>();
    }
  } else if (token == "CM" || token == "CM2" || token == "CM3") {
    CompressedMatrix cm;
    cm.ReadAfterToken(is, token);
    cm.CopyToMat(m);
  } else {
    LK_ERR << "Reading matrix: expected token FM, DM, CM, CM2 or CM3, got '"
           << token << "'";
  }
}

// ---- vectors -------------------------------------------------------------

template <typename Real>
void WriteKaldiVector(std::ostream &os, bool binary, const Vector<Real> &v) {
  const int32 dim = static_cast<int32>(v.size());
  if (binary) {
    WriteToken(os, true, VectorToken<Real>());
    WriteBasicType(os, true, dim);
    if (dim > 0)
      os.write(reinterpret_cast<const char *>(v.data()),
               static_cast<std::streamsize>(dim) * sizeof(Real));
  } else {
    os << " [ ";
    for (int32 i = 0; i < dim; ++i) os << v[i] << ' ';
    os << "]\n";
  }
  if (os.fail()) LK_ERR << "Error writing vector to stream";
}

template <typename Real>
void ReadKaldiVector(std::istream &is, bool binary, Vector<Real> *v) {
  if (!binary) {
    ReadTextVector(is, v);
    return;
  }
  std::string token;
  try {
    ReadToken(is, true, &token);
  } catch (const Error &) {
    LK_ERR << "Reading vector: expected token FV or DV, got "
           << DescribeNextBytes(is);
  }
  if (token != "FV" && token != "DV")
    LK_ERR << "Reading vector: expected token FV or DV, got '" << token << "'";
  int32 dim = ReadDim(is, "dimension", token);
  if (dim < 0) LK_ERR << "Reading " << token << ": impossible dimension " << dim;
  CheckReadSize(token, dim);
  if (token == VectorToken<Real>()) {
    Allocate(dim, 1, token, v);
    ReadRawBlock(is, -1, dim, token, v->data());
  } else if (token == "FV") {
    Vector<float> tmp;
    Allocate(dim, 1, token, &tmp);
    ReadRawBlock(is, -1, dim, token, tmp.data());
    *v = tmp.template cast<Real>();
  } else {
    Vector<double> tmp;
    Allocate(dim, 1, token, &tmp);
    ReadRawBlock(is, -1, dim, token, tmp.data());
    *v = tmp.template cast<Real>();
  }
}

// ---- ranges --------------------------------------------------------------

namespace {

// Parses "a:b", ":", "a:" or ":b" (inclusive) against [0, size).
// A last index below size + tolerance is allowed and clipped, as Kaldi
// allows for rows (segments rounded to 10 ms may overrun by a frame or two).
void ParseOneRange(const std::string &full, const std::string &part,
                   const char *what, int32 size, int32 tolerance,
                   int32 *offset, int32 *count) {
  size_t colon = part.find(':');
  if (colon == std::string::npos || part.find(':', colon + 1) != std::string::npos)
    LK_ERR << "Invalid range specifier '" << full << "': expected " << what
           << " range as first:last, got '" << part << "'";
  std::string a = part.substr(0, colon), b = part.substr(colon + 1);
  int32 first = 0, last = size - 1;
  if (!a.empty() && !ConvertStringToInteger(a, &first))
    LK_ERR << "Invalid range specifier '" << full << "': bad first " << what
           << " '" << a << "'";
  if (!b.empty() && !ConvertStringToInteger(b, &last))
    LK_ERR << "Invalid range specifier '" << full << "': bad last " << what
           << " '" << b << "'";
  if (first < 0 || first > last || first >= size ||
      static_cast<int64>(last) >= static_cast<int64>(size) + tolerance)
    LK_ERR << "Range specifier '" << full << "': " << what << "s " << first
           << ":" << last << " do not fit a matrix with " << size << " "
           << what << "s (valid: 0:" << (size - 1) << ")";
  if (last >= size) {
    LK_WARN << "Range specifier '" << full << "': " << what << "s " << first
            << ":" << last << " go beyond the " << size << " " << what
            << "s of the matrix; clipped";
    last = size - 1;
  }
  *offset = first;
  *count = last - first + 1;
}

}  // namespace

void ParseMatrixRange(const std::string &range, int32 num_rows,
                      int32 num_cols, int32 *row_offset, int32 *row_count,
                      int32 *col_offset, int32 *col_count) {
  std::string r = range;
  if (r.size() >= 2 && r.front() == '[' && r.back() == ']')
    r = r.substr(1, r.size() - 2);
  if (r.empty()) LK_ERR << "Empty range specifier '" << range << "'";
  std::vector<std::string> parts;
  SplitStringToVector(r, ",", false, &parts);
  if (parts.size() > 2 || parts[0].empty() ||
      (parts.size() == 2 && parts[1].empty()))
    LK_ERR << "Invalid range specifier '" << range
           << "': expected [r1:r2] or [r1:r2,c1:c2]";
  const int32 kRowTolerance = 3;
  ParseOneRange(range, parts[0], "row", num_rows, kRowTolerance, row_offset,
                row_count);
  if (parts.size() == 2) {
    ParseOneRange(range, parts[1], "column", num_cols, 0, col_offset,
                  col_count);
  } else {
    if (num_cols == 0)
      LK_ERR << "Range specifier '" << range << "' on an empty matrix";
    *col_offset = 0;
    *col_count = num_cols;
  }
}

// ---- holders -------------------------------------------------------------

template <typename Real>
void MatrixHolder<Real>::Write(std::ostream &os, bool binary, const T &t) {
  InitKaldiOutputStream(os, binary);
  WriteKaldiMatrix(os, binary, t);
}

template <typename Real>
void MatrixHolder<Real>::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  ReadKaldiMatrix(is, binary, &this->t_);
}

template <typename Real>
bool MatrixHolder<Real>::ExtractRange(const T &in, const std::string &range,
                                      T *out) {
  int32 ro, rc, co, cc;
  ParseMatrixRange(range, static_cast<int32>(in.rows()),
                   static_cast<int32>(in.cols()), &ro, &rc, &co, &cc);
  *out = in.block(ro, co, rc, cc);
  return true;
}

template <typename Real>
void VectorHolder<Real>::Write(std::ostream &os, bool binary, const T &t) {
  InitKaldiOutputStream(os, binary);
  WriteKaldiVector(os, binary, t);
}

template <typename Real>
void VectorHolder<Real>::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  ReadKaldiVector(is, binary, &this->t_);
}

#define LK_INSTANTIATE(Real)                                                 \
  template void WriteKaldiMatrix(std::ostream &, bool, const Matrix<Real> &); \
  template void ReadKaldiMatrix(std::istream &, bool, Matrix<Real> *);       \
  template void WriteKaldiVector(std::ostream &, bool, const Vector<Real> &); \
  template void ReadKaldiVector(std::istream &, bool, Vector<Real> *);       \
  template class MatrixHolder<Real>;                                         \
  template class VectorHolder<Real>;
LK_INSTANTIATE(float)
LK_INSTANTIATE(double)
#undef LK_INSTANTIATE

}  // namespace lipkit
