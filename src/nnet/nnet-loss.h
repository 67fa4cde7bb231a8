// nnet/nnet-loss.h -- frame-level targets and the cross-entropy objective.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_LOSS_H_
#define LIPKIT_NNET_NNET_LOSS_H_

#include <string>
#include <utility>
#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "util/kaldi-holder.h"

namespace lipkit {

/// Kaldi's Posterior: per frame, (class id, weight) pairs.
typedef std::vector<std::vector<std::pair<int32, BaseFloat>>> Posterior;

/// Table holder for Posterior in Kaldi's encoding.  Binary: int32 frame
/// count, then per frame an int32 count and (int32 id, float weight) pairs.
/// Text: "[ id weight id weight ] [ ... ]" on one line.
class PosteriorHolder : public HolderBase<Posterior> {
 public:
  typedef Posterior T;
  static void Write(std::ostream &os, bool binary, const T &t);
  void Read(std::istream &is);
};

/// Converts per-frame class ids (e.g. pdf ids from ali-to-pdf) to a
/// Posterior with weight 1.
void AlignmentToPosterior(const std::vector<int32> &ali, Posterior *post);

/// Targets of a block of frames in fixed width: row r has up to
/// ids.cols() entries; unused slots have id -1 and weight 0.
struct FrameTargets {
  Eigen::Matrix<int32, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> ids;
  MatrixF weights;
};

/// Accumulated cross-entropy statistics.
struct XentStats {
  double loss = 0.0;     ///< sum over frames of -sum_k t_k log y_k
  double frames = 0.0;   ///< sum of target weights
  double correct = 0.0;  ///< frames whose argmax output is the argmax target
  int64 num_frames = 0;  ///< rows seen
  void Add(const XentStats &o) {
    loss += o.loss;
    frames += o.frames;
    correct += o.correct;
    num_frames += o.num_frames;
  }
  double AvgLoss() const { return frames > 0 ? loss / frames : 0.0; }
  /// Frame accuracy in [0, 1].
  double Accuracy() const {
    return num_frames > 0 ? correct / num_frames : 0.0;
  }
};

/// Cross-entropy of the network output against the targets.  `output` is
/// posteriors (softmax output) or, if `log_output`, log-posteriors.  If
/// `diff` is non-null it receives d loss / d (softmax input), the logits,
/// which is y * sum_k t_k - t: the softmax Jacobian folded in, as it is
/// cheaper and more accurate than back-propagating -t / y through it.
/// Throws if a target id is outside [0, output.cols()).
template <typename Real>
void ComputeXent(const Matrix<Real> &output, bool log_output,
                 const FrameTargets &targets, XentStats *stats,
                 Matrix<Real> *diff);

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_LOSS_H_
