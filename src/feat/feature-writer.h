// feat/feature-writer.h -- writes feature matrices to a table row by row.
//
// For a binary archive ("ark:", "ark,scp:") the matrix header (Kaldi's "FM",
// rows, cols) goes out first and then each row as it is computed, so that
// memory does not grow with the length of an utterance (a 10-minute
// utterance's 40-dim matrix alone is 9.6 MB).  Other wspecifiers (text
// archives, scp-only writers) collect the rows and write the matrix through
// the ordinary table writer.  The bytes are those TableWriter writes.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_WRITER_H_
#define LIPKIT_FEAT_FEATURE_WRITER_H_

#include <memory>
#include <string>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"
#include "util/kaldi-table.h"

namespace lipkit {

class FeatureWriter {
 public:
  /// Opens or throws.
  explicit FeatureWriter(const std::string &wspecifier);
  ~FeatureWriter();

  /// Starts the matrix of `key`; num_rows may be -1 if unknown (rows are
  /// then collected in memory).
  void Begin(const std::string &key, int64 num_rows, int32 num_cols);
  void AddRow(const float *row);
  /// Finishes the matrix; throws if fewer or more rows came than promised.
  void End();
  /// Whether a matrix is between Begin() and End() with rows already out
  /// (an error then leaves the archive unusable).
  bool InMatrix() const { return in_matrix_; }
  /// Writes a whole matrix.
  void Write(const std::string &key, const MatrixF &m);
  /// False if anything failed (a pipe's exit status included).
  bool Close();

 private:
  bool streaming_ = false, flush_ = false, both_ = false;
  std::string wspecifier_, ark_name_;
  Output ark_, scp_;
  BaseFloatMatrixWriter table_;
  // current matrix
  bool in_matrix_ = false;
  std::string key_;
  int64 rows_ = 0, rows_done_ = 0;
  int32 cols_ = 0;
  MatrixF buffer_;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_WRITER_H_
