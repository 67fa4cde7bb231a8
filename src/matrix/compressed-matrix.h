// matrix/compressed-matrix.h -- Kaldi's lossy compressed matrices.
//
// Three on-disk forms, byte-compatible with Kaldi's CompressedMatrix:
//   "CM "  per-column headers (percentiles 0/25/75/100 as uint16) and one
//          byte per element, piecewise-linear between the percentiles;
//   "CM2 " a global range and two bytes (uint16) per element;
//   "CM3 " a global range and one byte per element.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_COMPRESSED_MATRIX_H_
#define LIPKIT_MATRIX_COMPRESSED_MATRIX_H_

#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "matrix/matrix-common.h"
#include "util/kaldi-holder.h"

namespace lipkit {

/// Kaldi's --compression-method values (CompressionMethod in Kaldi).
enum CompressionMethod {
  kAutomaticMethod = 1,  // CM if more than 8 rows, else CM2
  kSpeechFeature = 2,    // CM
  kTwoByteAuto = 3,      // CM2, range from the data
  kTwoByteSignedInteger = 4,  // CM2, for integer data in [-32768, 32767]
  kOneByteAuto = 5,      // CM3, range from the data
  kOneByteUnsignedInteger = 6,  // CM3, integers in [0, 255]
  kOneByteZeroOne = 7    // CM3, range [0, 1]
};

/// Converts a --compression-method value (1..7); throws on anything else.
CompressionMethod CompressionMethodFromInt(int32 method);

/// Lossy compressed matrix; the stored bytes are Kaldi's, so Write() after
/// Read() reproduces the input exactly.
class CompressedMatrix {
 public:
  CompressedMatrix() {}
  /// Same as CopyFromMat(m, method).
  template <typename Real>
  explicit CompressedMatrix(const Matrix<Real> &m,
                            CompressionMethod method = kAutomaticMethod) {
    CopyFromMat(m, method);
  }
  /// Compresses m exactly as Kaldi's CompressedMatrix::CopyFromMat does.
  /// A matrix with no rows (or no columns) becomes the empty matrix.
  /// Throws if m holds NaN or infinite values (they cannot be compressed).
  template <typename Real>
  void CopyFromMat(const Matrix<Real> &m,
                   CompressionMethod method = kAutomaticMethod);
  /// Decompresses into *m (resized).
  template <typename Real>
  void CopyToMat(Matrix<Real> *m) const;
  int32 NumRows() const;
  int32 NumCols() const;
  /// Writes "CM "/"CM2 "/"CM3 " and the data (no "\0B" header).  In text
  /// mode writes the decompressed matrix as Kaldi does.
  void Write(std::ostream &os, bool binary) const;
  /// Reads a compressed matrix whose token has not been consumed yet.  In
  /// text mode reads a plain text matrix and compresses it.
  void Read(std::istream &is, bool binary);
  /// Binary only: reads the data that follows the token `token` ("CM",
  /// "CM2" or "CM3"), which the caller has already consumed (used by
  /// ReadKaldiMatrix, which dispatches on the token).
  void ReadAfterToken(std::istream &is, const std::string &token);
  /// "CM", "CM2", "CM3", or "" for an empty matrix.
  const std::string &Format() const { return format_; }
  bool Empty() const { return data_.empty(); }
  /// Byte size of the data (for tests and benchmarks).
  size_t DataSize() const { return data_.size(); }

 private:
  // Raw bytes exactly as stored after the token: the global header, then
  // per-column headers (CM only), then the element bytes.
  std::vector<unsigned char> data_;
  std::string format_;  // "CM", "CM2", "CM3" or "" if empty
};

/// Table holder for compressed matrices (copy-feats --compress).
class CompressedMatrixHolder : public HolderBase<CompressedMatrix> {
 public:
  typedef CompressedMatrix T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_COMPRESSED_MATRIX_H_
