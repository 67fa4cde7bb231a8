// matrix/kaldi-matrix.h -- Kaldi's binary and text encodings of matrices and
// vectors, and their table holders.
//
// Binary: token "FM "/"DM " (float/double), int32 rows, int32 cols (each with
// a size byte), then the data row by row; vectors "FV "/"DV ", int32 dim,
// data.  Text: " [\n  1 2 \n  3 4 ]\n" and " [ 1 2 3 ]\n".  Reading accepts
// either precision in binary, and Kaldi's compressed forms CM, CM2 and CM3.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_MATRIX_KALDI_MATRIX_H_
#define LIPKIT_MATRIX_KALDI_MATRIX_H_

#include <istream>
#include <ostream>
#include <string>

#include "matrix/matrix-common.h"
#include "util/kaldi-holder.h"

namespace lipkit {

/// Writes m without the "\0B" header (the holder writes that).  Binary:
/// "FM "/"DM " by Real.  Text uses the stream's precision (7 digits after
/// InitKaldiOutputStream).  A matrix with 0 rows or 0 columns is written as
/// Kaldi's empty 0 x 0 matrix.  Throws if the stream fails.
template <typename Real>
void WriteKaldiMatrix(std::ostream &os, bool binary, const Matrix<Real> &m);
/// Reads any Kaldi matrix encoding (FM, DM, CM, CM2, CM3, text).
/// FM into double and DM into float convert; compressed forms decompress.
/// Text accepts inf, -inf and nan.  Throws lipkit::Error on bad or
/// truncated input, saying what was expected.
template <typename Real>
void ReadKaldiMatrix(std::istream &is, bool binary, Matrix<Real> *m);

/// Binary "FV "/"DV ", int32 dim, data; text " [ 1 2 3 ]\n".
template <typename Real>
void WriteKaldiVector(std::ostream &os, bool binary, const Vector<Real> &v);
/// Reads FV or DV (converting) or text; throws on bad input.
template <typename Real>
void ReadKaldiVector(std::istream &is, bool binary, Vector<Real> *v);

/// Parses "[r1:r2]" or "[r1:r2,c1:c2]" (inclusive, either part may be
/// empty to mean all, e.g. "[:,2:5]") against a matrix of the given size.
/// The brackets are optional; "r1:" and ":r2" leave out one end.  As in
/// Kaldi, r2 may exceed the last row by up to 2 (segment rounding); it is
/// clipped with a warning.  Throws with a clear message when it does not fit.
void ParseMatrixRange(const std::string &range, int32 num_rows,
                      int32 num_cols, int32 *row_offset, int32 *row_count,
                      int32 *col_offset, int32 *col_count);

/// Table holder for matrices: Write() writes "\0B" (binary) then the
/// matrix; Read() reads the header then any matrix encoding.
template <typename Real>
class MatrixHolder : public HolderBase<Matrix<Real>> {
 public:
  typedef Matrix<Real> T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
  /// *out = the block of `in` that `range` names (see ParseMatrixRange).
  static bool ExtractRange(const T &in, const std::string &range, T *out);
};

/// Table holder for vectors (FV/DV).
template <typename Real>
class VectorHolder : public HolderBase<Vector<Real>> {
 public:
  typedef Vector<Real> T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

}  // namespace lipkit

#endif  // LIPKIT_MATRIX_KALDI_MATRIX_H_
