// feat/feature-functions.h -- operations on feature matrices (one row per
// frame): deltas, splicing, CMVN statistics and normalisation,
// subsampling, column selection, pasting, linear and affine transforms.
// The arithmetic follows Kaldi's (float where Kaldi is float, double where
// it accumulates in double), so outputs equal Kaldi's within 1e-4.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_FUNCTIONS_H_
#define LIPKIT_FEAT_FEATURE_FUNCTIONS_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

/// Options of add-deltas (Kaldi's names and defaults).
struct DeltaFeaturesOptions {
  int32 order = 2;   ///< 1: deltas, 2: deltas and delta-deltas
  int32 window = 2;  ///< each delta uses 2 * window + 1 frames
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Kaldi's delta filters: scales[i] has 4 i window + 1 taps (scales[0] = [1]).
std::vector<std::vector<float>> DeltaScales(const DeltaFeaturesOptions &opts);

/// Appends deltas: out is T x (order + 1) D; frames beyond the edges are
/// the first or last frame.
void ComputeDeltas(const DeltaFeaturesOptions &opts, const MatrixF &in,
                   MatrixF *out);

/// Stacks each frame with its left and right neighbours (edge frames
/// repeated): out is T x (left + 1 + right) D.
void SpliceFrames(const MatrixF &in, int32 left, int32 right, MatrixF *out);

/// Adds a matrix's CMVN statistics to stats, Kaldi's layout: 2 x (D + 1),
/// row 0 the sums and the count in the last column, row 1 the sums of
/// squares.  stats must be 2 x (D + 1) (zero it to start).
void AccCmvnStats(const MatrixF &feats, MatrixD *stats);

/// Normalises feats in place with stats (1 or 2 rows x D + 1): subtracts
/// the mean, and divides by the standard deviation if norm_vars.  Throws
/// if the dimensions do not match or the count is below 1.
void ApplyCmvn(const MatrixD &stats, bool norm_vars, MatrixF *feats);

/// Every n-th frame from offset; n < 0 repeats each frame -n times.
void SubsampleFeats(const MatrixF &in, int32 n, int32 offset, MatrixF *out);

/// Parses a column list such as "0-12,15,20-22" (inclusive ranges);
/// throws on a malformed list.
std::vector<int32> ParseColumnList(const std::string &list);

/// out = the listed columns of in; throws if one is out of range.
void SelectColumns(const MatrixF &in, const std::vector<int32> &cols,
                   MatrixF *out);

/// out = [in_1 in_2 ...], each truncated to the shortest; throws if the
/// lengths differ by more than tolerance frames.
void PasteFeats(const std::vector<const MatrixF *> &in, int32 tolerance,
                MatrixF *out);

/// out = in T^T for a linear transform (D' x D) or in T'^T + b for an
/// affine one (D' x (D + 1), last column b).  Throws on a dimension
/// mismatch.
void TransformFeats(const MatrixF &transform, const MatrixF &in, MatrixF *out);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_FUNCTIONS_H_
