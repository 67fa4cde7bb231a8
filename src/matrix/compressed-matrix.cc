// matrix/compressed-matrix.cc
//
// The arithmetic below reproduces Kaldi's bit for bit, including which
// operations happen in float and which in double (Kaldi mixes float
// variables with double literals such as 0.499 and 1/64.0); changing a
// literal's type or the order of operations changes the stored bytes.
// Kaldi is built for plain SSE2, so a*b+c is two roundings there; with
// -march=native GCC would fuse it into one FMA (in C++ mode even with
// -std=c++17) and change the decoded values, hence the pragma.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#pragma GCC optimize("fp-contract=off")
#include "matrix/compressed-matrix.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "base/log.h"
#include "base/read-limits.h"
#include "matrix/kaldi-matrix.h"
#include "util/io-funcs.h"

namespace lipkit {

namespace {

// The stored global header (Kaldi's GlobalHeader without its leading
// "format" field, which is implied by the token).
struct Header {
  float min_value;
  float range;
  int32 num_rows;
  int32 num_cols;
};
static_assert(sizeof(Header) == 16, "header layout");

struct ColHeader {
  uint16 p0, p25, p75, p100;
};
static_assert(sizeof(ColHeader) == 8, "column header layout");

// Bytes of data after the token, header included; -1 if impossible.
int64 StoredSize(const std::string &format, int64 rows, int64 cols) {
  int64 h = sizeof(Header);
  if (format == "CM") return h + cols * (sizeof(ColHeader) + rows);
  if (format == "CM2") return h + 2 * rows * cols;
  if (format == "CM3") return h + rows * cols;
  return -1;
}

Header GetHeader(const std::vector<unsigned char> &data) {
  Header h;
  std::memcpy(&h, data.data(), sizeof(h));
  return h;
}

uint16 FloatToUint16(const Header &h, float value) {
  float f = (value - h.min_value) / h.range;
  if (f > 1.0f) f = 1.0f;
  if (f < 0.0f) f = 0.0f;
  return static_cast<uint16>(
      static_cast<int>(static_cast<double>(f * 65535.0f) + 0.499));
}

uint8 FloatToUint8(const Header &h, float value) {
  float f = (value - h.min_value) / h.range;
  if (f > 1.0f) f = 1.0f;
  if (f < 0.0f) f = 0.0f;
  return static_cast<uint8>(
      static_cast<int>(static_cast<double>(f * 255.0f) + 0.499));
}

float Uint16ToFloat(const Header &h, uint16 value) {
  // 1.52590218966964e-05 is 1/65535, as a float constant in Kaldi.
  return h.min_value +
         h.range * 1.52590218966964e-05F * static_cast<float>(value);
}

// Piecewise-linear byte code: [p0,p25) -> 0..64, [p25,p75) -> 64..192,
// [p75,p100] -> 192..255.
uint8 FloatToChar(float p0, float p25, float p75, float p100, float value) {
  int ans;
  if (value < p25) {
    float f = (value - p0) / (p25 - p0);
    ans = static_cast<int>(static_cast<double>(f * 64.0f) + 0.5);
    ans = std::min(std::max(ans, 0), 64);
  } else if (value < p75) {
    float f = (value - p25) / (p75 - p25);
    ans = 64 + static_cast<int>(static_cast<double>(f * 128.0f) + 0.5);
    ans = std::min(std::max(ans, 64), 192);
  } else {
    float f = (value - p75) / (p100 - p75);
    ans = 192 + static_cast<int>(static_cast<double>(f * 63.0f) + 0.5);
    ans = std::min(std::max(ans, 192), 255);
  }
  return static_cast<uint8>(ans);
}

float CharToFloat(float p0, float p25, float p75, float p100, uint8 value) {
  int v = value;
  if (v <= 64) {
    return static_cast<float>(
        p0 + static_cast<double>((p25 - p0) * static_cast<float>(v)) *
                 (1 / 64.0));
  } else if (v <= 192) {
    return static_cast<float>(
        p25 + static_cast<double>((p75 - p25) * static_cast<float>(v - 64)) *
                  (1 / 128.0));
  } else {
    return static_cast<float>(
        p75 + static_cast<double>((p100 - p75) * static_cast<float>(v - 192)) *
                  (1 / 63.0));
  }
}

// Percentiles 0, 25, 75, 100 of one column as uint16 codes, forced to be
// strictly increasing (the byte code divides by their differences).
template <typename Real>
ColHeader ComputeColHeader(const Header &h, std::vector<Real> *col) {
  std::vector<Real> &s = *col;
  const int32 n = static_cast<int32>(s.size());
  ColHeader c;
  if (n >= 5) {
    const int32 q = n / 4;
    // Only the order statistics 0, q, 3q and n-1 are needed.
    std::nth_element(s.begin(), s.begin() + q, s.end());
    std::nth_element(s.begin(), s.begin(), s.begin() + q);
    std::nth_element(s.begin() + q + 1, s.begin() + 3 * q, s.end());
    std::nth_element(s.begin() + 3 * q + 1, s.end() - 1, s.end());
    c.p0 = std::min<uint16>(FloatToUint16(h, s[0]), 65532);
    c.p25 = std::min<uint16>(
        std::max<uint16>(FloatToUint16(h, s[q]), c.p0 + 1), 65533);
    c.p75 = std::min<uint16>(
        std::max<uint16>(FloatToUint16(h, s[3 * q]), c.p25 + 1), 65534);
    c.p100 = std::max<uint16>(FloatToUint16(h, s[n - 1]), c.p75 + 1);
  } else {
    std::sort(s.begin(), s.end());
    c.p0 = std::min<uint16>(FloatToUint16(h, s[0]), 65532);
    c.p25 = n > 1 ? std::min<uint16>(
                        std::max<uint16>(FloatToUint16(h, s[1]), c.p0 + 1),
                        65533)
                  : static_cast<uint16>(c.p0 + 1);
    c.p75 = n > 2 ? std::min<uint16>(
                        std::max<uint16>(FloatToUint16(h, s[2]), c.p25 + 1),
                        65534)
                  : static_cast<uint16>(c.p25 + 1);
    c.p100 = n > 3 ? std::max<uint16>(FloatToUint16(h, s[3]), c.p75 + 1)
                   : static_cast<uint16>(c.p75 + 1);
  }
  return c;
}

}  // namespace

CompressionMethod CompressionMethodFromInt(int32 method) {
  if (method < 1 || method > 7)
    LK_ERR << "Invalid compression method " << method
           << " (expected 1..7, see --compression-method)";
  return static_cast<CompressionMethod>(method);
}

int32 CompressedMatrix::NumRows() const {
  return data_.empty() ? 0 : GetHeader(data_).num_rows;
}

int32 CompressedMatrix::NumCols() const {
  return data_.empty() ? 0 : GetHeader(data_).num_cols;
}

template <typename Real>
void CompressedMatrix::CopyFromMat(const Matrix<Real> &m,
                                   CompressionMethod method) {
  data_.clear();
  format_.clear();
  if (m.rows() == 0 || m.cols() == 0) return;
  if (!m.allFinite())
    LK_ERR << "Cannot compress a matrix with NaN or infinite values ("
           << m.rows() << " x " << m.cols() << ")";
  if (method == kAutomaticMethod)
    method = m.rows() > 8 ? kSpeechFeature : kTwoByteAuto;
  Header h;
  h.num_rows = static_cast<int32>(m.rows());
  h.num_cols = static_cast<int32>(m.cols());
  switch (method) {
    case kSpeechFeature:
      format_ = "CM";
      break;
    case kTwoByteAuto:
    case kTwoByteSignedInteger:
      format_ = "CM2";
      break;
    case kOneByteAuto:
    case kOneByteUnsignedInteger:
    case kOneByteZeroOne:
      format_ = "CM3";
      break;
    default:
      LK_ERR << "Invalid compression method " << static_cast<int>(method);
  }
  switch (method) {
    case kSpeechFeature:
    case kTwoByteAuto:
    case kOneByteAuto: {
      // A plain loop: Eigen's vectorized minCoeff() trips a false
      // -Wmaybe-uninitialized with AVX-512 in GCC 12.
      const Real *p = m.data();
      Real lo = p[0], hi = p[0];
      for (int64 i = 1, n = static_cast<int64>(m.size()); i < n; ++i) {
        lo = std::min(lo, p[i]);
        hi = std::max(hi, p[i]);
      }
      float min_value = static_cast<float>(lo);
      float max_value = static_cast<float>(hi);
      // A constant matrix still needs a positive range.
      if (max_value == min_value)
        max_value = static_cast<float>(
            min_value + (1.0 + std::fabs(static_cast<double>(min_value))));
      h.min_value = min_value;
      h.range = max_value - min_value;
      if (!std::isfinite(h.min_value) || !std::isfinite(h.range) ||
          !(h.range > 0.0f))
        LK_ERR << "Cannot compress a matrix with values from " << lo << " to "
               << hi << ": the range does not fit a float";
      break;
    }
    case kTwoByteSignedInteger:
      h.min_value = -32768.0f;
      h.range = 65535.0f;
      break;
    case kOneByteUnsignedInteger:
      h.min_value = 0.0f;
      h.range = 255.0f;
      break;
    default:  // kOneByteZeroOne
      h.min_value = 0.0f;
      h.range = 1.0f;
      break;
  }
  const int32 rows = h.num_rows, cols = h.num_cols;
  data_.resize(StoredSize(format_, rows, cols));
  std::memcpy(data_.data(), &h, sizeof(h));
  unsigned char *body = data_.data() + sizeof(h);
  if (format_ == "CM") {
    unsigned char *col_headers = body;
    unsigned char *bytes = body + sizeof(ColHeader) * cols;
    std::vector<Real> col(rows);
    for (int32 c = 0; c < cols; ++c) {
      for (int32 r = 0; r < rows; ++r) col[r] = m(r, c);
      ColHeader ch = ComputeColHeader(h, &col);
      std::memcpy(col_headers + sizeof(ColHeader) * c, &ch, sizeof(ch));
      float p0 = Uint16ToFloat(h, ch.p0), p25 = Uint16ToFloat(h, ch.p25),
            p75 = Uint16ToFloat(h, ch.p75), p100 = Uint16ToFloat(h, ch.p100);
      uint8 *out = bytes + static_cast<size_t>(rows) * c;
      for (int32 r = 0; r < rows; ++r)
        out[r] = FloatToChar(p0, p25, p75, p100, static_cast<float>(m(r, c)));
    }
  } else if (format_ == "CM2") {
    const Real *in = m.data();
    for (int64 i = 0, n = static_cast<int64>(rows) * cols; i < n; ++i) {
      uint16 v = FloatToUint16(h, static_cast<float>(in[i]));
      std::memcpy(body + 2 * i, &v, 2);
    }
  } else {
    const Real *in = m.data();
    for (int64 i = 0, n = static_cast<int64>(rows) * cols; i < n; ++i)
      body[i] = FloatToUint8(h, static_cast<float>(in[i]));
  }
}

template <typename Real>
void CompressedMatrix::CopyToMat(Matrix<Real> *m) const {
  if (data_.empty()) {
    m->resize(0, 0);
    return;
  }
  const Header h = GetHeader(data_);
  const int32 rows = h.num_rows, cols = h.num_cols;
  m->resize(rows, cols);
  const unsigned char *body = data_.data() + sizeof(h);
  if (format_ == "CM") {
    const unsigned char *bytes = body + sizeof(ColHeader) * cols;
    Real table[256];
    for (int32 c = 0; c < cols; ++c) {
      ColHeader ch;
      std::memcpy(&ch, body + sizeof(ColHeader) * c, sizeof(ch));
      float p0 = Uint16ToFloat(h, ch.p0), p25 = Uint16ToFloat(h, ch.p25),
            p75 = Uint16ToFloat(h, ch.p75), p100 = Uint16ToFloat(h, ch.p100);
      // A column has only 256 possible values; decode each once.
      for (int v = 0; v < 256; ++v)
        table[v] = CharToFloat(p0, p25, p75, p100, static_cast<uint8>(v));
      const unsigned char *in = bytes + static_cast<size_t>(rows) * c;
      for (int32 r = 0; r < rows; ++r) (*m)(r, c) = table[in[r]];
    }
  } else if (format_ == "CM2") {
    const float increment = static_cast<float>(h.range * (1.0 / 65535.0));
    Real *out = m->data();
    for (int64 i = 0, n = static_cast<int64>(rows) * cols; i < n; ++i) {
      uint16 v;
      std::memcpy(&v, body + 2 * i, 2);
      out[i] = h.min_value + static_cast<float>(v) * increment;
    }
  } else {
    const float increment = static_cast<float>(h.range * (1.0 / 255.0));
    Real *out = m->data();
    for (int64 i = 0, n = static_cast<int64>(rows) * cols; i < n; ++i)
      out[i] = h.min_value + static_cast<float>(body[i]) * increment;
  }
}

void CompressedMatrix::Write(std::ostream &os, bool binary) const {
  if (binary) {
    if (data_.empty()) {
      // Kaldi writes its whole 20-byte in-memory header (a zero "format"
      // field, then min, range, rows and cols, all zero).
      WriteToken(os, true, "CM");
      const char zeros[20] = {0};
      os.write(zeros, sizeof(zeros));
    } else {
      WriteToken(os, true, format_);
      os.write(reinterpret_cast<const char *>(data_.data()),
               static_cast<std::streamsize>(data_.size()));
    }
  } else {
    Matrix<float> m;
    CopyToMat(&m);
    WriteKaldiMatrix(os, false, m);
  }
  if (os.fail()) LK_ERR << "Error writing compressed matrix to stream";
}

void CompressedMatrix::ReadAfterToken(std::istream &is,
                                      const std::string &token) {
  data_.clear();
  format_.clear();
  if (token != "CM" && token != "CM2" && token != "CM3")
    LK_ERR << "Reading compressed matrix: expected token CM, CM2 or CM3, got '"
           << token << "'";
  Header h;
  is.read(reinterpret_cast<char *>(&h), sizeof(h));
  if (is.gcount() != static_cast<std::streamsize>(sizeof(h)))
    LK_ERR << "Reading compressed matrix (" << token
           << "): truncated header: expected " << sizeof(h)
           << " bytes, got " << is.gcount();
  if (h.num_cols == 0 || h.num_rows == 0) {
    if (h.num_rows != 0 || h.num_cols != 0)
      LK_ERR << "Reading compressed matrix (" << token
             << "): impossible dimensions " << h.num_rows << " x "
             << h.num_cols;
    // Kaldi's empty matrix has 4 more zero bytes (see Write()); Kaldi's own
    // reader leaves them in the stream.  They cannot begin a key, so they
    // are consumed here.
    for (int i = 0; i < 4 && is.peek() == 0; ++i) is.get();
    return;
  }
  CheckReadSize("compressed matrix (" + token + ")", h.num_rows, h.num_cols);
  int64 size = StoredSize(token, h.num_rows, h.num_cols);
  // The buffer grows (doubling, from 16 MB) only as data actually arrives,
  // so a corrupt header cannot make us allocate and zero gigabytes; typical
  // matrices are read in one call.
  const int64 kFirstChunk = 16 << 20;
  const int64 hs = static_cast<int64>(sizeof(h));
  const int64 rest = size - hs;
  int64 got = 0;
  data_.resize(hs + std::min(rest, kFirstChunk));
  std::memcpy(data_.data(), &h, sizeof(h));
  while (true) {
    int64 want = static_cast<int64>(data_.size()) - hs - got;
    is.read(reinterpret_cast<char *>(data_.data() + hs + got), want);
    got += is.gcount();
    if (is.gcount() != want || got == rest) break;
    data_.resize(hs + std::min(rest, 2 * got));
  }
  if (got != rest) {
    data_.clear();
    LK_ERR << "Reading compressed matrix (" << token << ", " << h.num_rows
           << " x " << h.num_cols << "): truncated: expected " << rest
           << " bytes of data, got " << got << " before end of file";
  }
  format_ = token;
}

void CompressedMatrix::Read(std::istream &is, bool binary) {
  if (binary && Peek(is, true) == 'C') {
    std::string token;
    ReadToken(is, true, &token);
    ReadAfterToken(is, token);
    return;
  }
  // A plain matrix (binary FM/DM or text) is compressed as Kaldi does.
  Matrix<float> m;
  ReadKaldiMatrix(is, binary, &m);
  CopyFromMat(m);
}

void CompressedMatrixHolder::Write(std::ostream &os, bool binary,
                                   const T &t) {
  InitKaldiOutputStream(os, binary);
  t.Write(os, binary);
}

void CompressedMatrixHolder::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  t_.Read(is, binary);
}

template void CompressedMatrix::CopyFromMat(const Matrix<float> &,
                                            CompressionMethod);
template void CompressedMatrix::CopyFromMat(const Matrix<double> &,
                                            CompressionMethod);
template void CompressedMatrix::CopyToMat(Matrix<float> *) const;
template void CompressedMatrix::CopyToMat(Matrix<double> *) const;

}  // namespace lipkit
