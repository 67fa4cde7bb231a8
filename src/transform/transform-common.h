// transform/transform-common.h -- what the transform estimators share:
// composing linear and affine transforms, applying a transform to a model's
// means, silence weighting of aligned frames, and grouping an utterance's
// frames by the pdf of their transition-ids.
//
// A linear transform is D' x D (y = A x); an affine one is D' x (D + 1),
// its last column the offset (y = A x + b), as transform-feats applies them.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TRANSFORM_TRANSFORM_COMMON_H_
#define LIPKIT_TRANSFORM_TRANSFORM_COMMON_H_

#include <istream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "gmm/am-diag-gmm.h"
#include "hmm/transition-model.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

/// c = a b, b applied to the features first (Kaldi's ComposeTransforms).
/// If a has as many columns as b has rows, the plain product.  If a is
/// affine (one column more than b has rows), b is extended by the row
/// [0 ... 0 1]: when b_is_affine its last column is b's offset, otherwise b
/// also gets a zero offset column, so c is affine either way.  Throws on
/// other shapes, naming both.
void ComposeTransforms(const MatrixF &a, const MatrixF &b, bool b_is_affine,
                       MatrixF *c);

/// Means <- A mu (linear, D x D) or A mu + b (affine, D x (D + 1)) for every
/// Gaussian of every pdf; variances and weights are kept, gconsts
/// recomputed.  Throws unless the transform has D rows and D or D + 1
/// columns for the model's dimension D.
void TransformAmMeans(const MatrixF &transform, AmDiagGmm *am);

/// --silence-phones and --silence-weight, as Kaldi's weight-silence-post
/// applies them to posteriors: frames whose phone is a silence phone count
/// silence_weight instead of 1 (0 drops them).
struct SilenceWeightOptions {
  std::string silence_phones;  ///< colon-separated phone ids, e.g. "1:2:3"
  float silence_weight = 1.0f;
  void Register(OptionsItf *opts);
  /// Throws if the list is not colon-separated positive integers or the
  /// weight is negative.
  void Validate() const;
  std::string ToString() const;
  /// The parsed phone set (empty if none).
  std::set<int32> PhoneSet() const;
};

/// The frames of one utterance that one pdf owns, with their weights.
struct PdfFrames {
  int32 pdf = -1;
  std::vector<int32> frames;  ///< frame indices in the utterance
  MatrixF feats;              ///< those rows of the features
  VectorF weights;            ///< per frame, > 0
};

/// Checks one utterance (alignment as long as the features, every value a
/// transition-id of tm, every feature finite) and groups its frames by pdf
/// in order of first appearance, leaving out frames of weight 0.  Returns
/// false with *error saying what is wrong (frame, value) if a check fails.
bool GroupFramesByPdf(const TransitionModel &tm, const MatrixF &feats,
                      const std::vector<int32> &alignment,
                      const std::set<int32> &silence_phones,
                      float silence_weight, std::vector<PdfFrames> *groups,
                      std::string *error);

/// Kaldi's SpMatrix encoding of a symmetric matrix: binary "DP ", int32 n,
/// the lower triangle row by row (n (n + 1) / 2 doubles); text "[\n", row j
/// with its j + 1 values, "]" after the last.  Only the lower triangle of m
/// is written.
void WritePackedSymmetric(std::ostream &os, bool binary, const MatrixD &m);
/// Reads FP or DP (binary) or the text form into a full symmetric matrix;
/// throws on bad or truncated input, saying what was expected.
void ReadPackedSymmetric(std::istream &is, bool binary, MatrixD *m);

/// True if `name` is an rspecifier (ark:..., scp:...), false if it is a
/// plain rxfilename (a single object).
bool IsTableSpecifier(const std::string &name);

}  // namespace lipkit

#endif  // LIPKIT_TRANSFORM_TRANSFORM_COMMON_H_
