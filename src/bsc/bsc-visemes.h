// bsc/bsc-visemes.h -- ARKit blendshape coefficients to viseme weights.
//
// A viseme table (conf/visemes_arkit.txt, the format of
// bsc/bsc-weight-table.h) gives, for each viseme, the ARKit pose that makes
// it: "<viseme> <shape>=<weight> ...", shapes it does not name at 0 (so a
// line without shapes, sil, is the neutral face).  Shape names must be
// ARKit's (the 52 of ARFaceAnchor.BlendShapeLocation, exact case) and
// weights in [0, 1].  The output columns are the visemes in the table's
// order (the shipped table: the 15 Oculus/Meta visemes, sil PP FF TH DD kk
// CH SS nn RR aa E I O U, conf/viseme_names.txt).
//
// Each frame is decomposed as a non-negative mix of the poses: with P the
// poses (one column per viseme, one row per shape some viseme uses) and f
// the frame's values of those shapes,
//   min_x ||P x - f||^2 + ridge ||x||^2   subject to   x >= 0, sum(x) = 1.
// The equality is imposed by the method of weighting (Lawson and Hanson,
// "Solving Least Squares Problems", chapter 22): the row sum_weight * 1^T
// with target sum_weight is appended to P (and sqrt(ridge) I, target 0, when
// ridge > 0), the result solved by NNLS (bsc/nnls.h), and x divided by its
// sum, which the heavy row has already brought to within about
// 1 / sum_weight^2 of 1.  Since sil's pose is all zero it takes up whatever
// weight the others leave: a half-open "aa" frame is aa 0.5 + sil 0.5.
// Input shapes no viseme uses (eyes, brows) do not enter the fit; shapes of
// the table the input lacks count as 0.
//
// A pose that is not itself a mix of the others (VisemeTable::MixedVisemes
// finds those that are) comes out alone, at whatever intensity: the fit of
// 0.4 x its pose is 0.4 of it and 0.6 sil.  Mixes of several visemes need
// not be unique: the shipped table's 15 poses with the sum row have rank
// 12, not 15 (sil, TH, DD, kk, SS, nn, aa, E and I differ only in jawOpen,
// mouthLowerDown, mouthUpperUp, mouthStretch and mouthSmile), so some
// frames have several equally good decompositions, all of which rebuild
// the same face from the poses; NNLS returns one of them.  ridge > 0 makes
// the solution unique (and shares weight among look-alike visemes) at the
// price of a slightly worse fit.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_VISEMES_H_
#define LIPKIT_BSC_BSC_VISEMES_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-weight-table.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

/// True if `name` is one of ARKit's 52 blendshape names (exact case).
bool IsArkitShapeName(const std::string &name);

/// The ARKit poses of a weight table (conf/visemes_arkit.txt,
/// conf/mouth_shapes_arkit.txt): *shapes gets the shapes its entries name,
/// in first-use order, and *poses their weights, shapes x entries.  Throws,
/// naming the line and the entry ("<entry_what> '<name>'"), on a name that
/// is not ARKit's (with the right case where only the case is wrong) or a
/// weight outside [0, 1].
void ArkitPosesOfTable(const WeightTable &table, const std::string &entry_what,
                       std::vector<std::string> *shapes, MatrixD *poses);

/// The viseme poses of a table such as conf/visemes_arkit.txt.
class VisemeTable {
 public:
  /// Reads an rxfilename; errors name the file and line.
  static VisemeTable Read(const std::string &rxfilename);
  /// Parses the text of a table; `source` is used in messages.  Throws on a
  /// shape that is not an ARKit name (naming the line and the name, with the
  /// right case where only that is wrong), a weight outside [0, 1], and the
  /// format errors of WeightTable::Parse.
  static VisemeTable Parse(const std::string &text, const std::string &source);

  int32 NumVisemes() const { return names_.Dim(); }
  /// Viseme names in table order (the output columns).
  const BscNames &Names() const { return names_; }
  /// The shapes some viseme uses, in order of first use in the file.
  const std::vector<std::string> &Shapes() const { return shapes_; }
  /// Shapes().size() x NumVisemes(): column v is viseme v's pose.
  const MatrixD &Poses() const { return poses_; }
  const std::string &Source() const { return source_; }

  /// Visemes whose pose is itself a mix of the others' (sum-to-one, within
  /// 1e-6 of it in least squares): a frame of such a pose comes out as that
  /// mix, so the viseme never shows.  For each, *mixes (if given) gets a
  /// description such as "nn = 0.53 kk + 0.26 TH + 0.21 sil".
  std::vector<std::string> MixedVisemes(
      std::vector<std::string> *mixes = nullptr) const;

 private:
  BscNames names_;
  std::vector<std::string> shapes_;
  MatrixD poses_;
  std::string source_;
};

struct VisemeSolverOptions {
  double sum_weight = 100.0;  ///< weight of the sum-to-one row
  double ridge = 0.0;         ///< ridge penalty on the weights
  /// Registers --sum-weight and --ridge.
  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Decomposes frames of BSCs (columns named by `input`) into viseme weights.
class VisemeSolver {
 public:
  VisemeSolver(const VisemeTable &table, const BscNames &input,
               const VisemeSolverOptions &opts);

  int32 NumVisemes() const { return static_cast<int32>(poses_.cols()); }
  int32 InputDim() const { return input_dim_; }
  /// Shapes of the table that the input lacks (they count as 0).
  const std::vector<std::string> &MissingShapes() const { return missing_; }
  /// Input columns no viseme uses (left out of the fit).
  const std::vector<std::string> &IgnoredShapes() const { return ignored_; }
  /// Number of input columns that enter the fit.
  int32 NumUsedShapes() const { return num_used_; }

  /// One frame (InputDim() finite values): *weights gets NumVisemes()
  /// values >= 0 that sum to 1.  Returns the fit's residual norm
  /// ||P x - f|| over the table's shapes.  Throws if NNLS does not converge.
  double SolveFrame(const float *frame, VectorD *weights) const;

  /// Every row of `bsc`; *visemes is bsc.rows() x NumVisemes().  Throws,
  /// naming the frame (0-based) and column, on a value that is not finite,
  /// and on a column count other than InputDim().  Adds the squared
  /// residuals to *sum_sq_residual when given.
  void Solve(const MatrixF &bsc, MatrixF *visemes,
             double *sum_sq_residual = nullptr) const;

 private:
  int32 input_dim_ = 0;
  int32 num_used_ = 0;
  MatrixD poses_;              // shapes x visemes
  std::vector<int32> column_;  // shape k's input column, or -1 (missing)
  MatrixD system_;             // poses_ with the ridge and sum rows
  double sum_weight_ = 0;
  std::vector<std::string> missing_, ignored_;
  std::vector<std::string> input_names_;
};

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_VISEMES_H_
