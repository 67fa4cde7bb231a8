// bsc/bsc-postprocess.h -- post-processing of predicted BSCs before
// rendering (the paper's section 4.2).
//
// The steps, each with the paper's value as default:
//   1. moving median of length 5 (smooths abrupt changes);
//   2. bias normalisation: per coefficient, a moving minimum over a window
//      of 60 frames, then the average of those minima over a window of 60
//      frames, subtracted from the (median-filtered) coefficient;
//   3. scale: a global factor 1.5, an extra factor 2.5 on mouthPucker and
//      mouthFunnel, and optional per-coefficient factors from a file (all
//      factors multiply);
//   4. clamp to [0, 1].
//
// Reading of "Within this window, the minima of the BSCs are estimated and
// averaged. This average is then subtracted from the BSCs": for frame t and
// coefficient j, the minimum of coefficient j is taken over the 60-frame
// window around each frame s, giving a lower envelope min_j(s); the bias at
// t is the mean of min_j(s) over the 60 frames s of the window around t.  So
// each coefficient loses its own slowly varying floor (the rest level the
// network predicts for it), not one number shared by all coefficients, and
// the floor moves with the speaker rather than being one constant per
// utterance.  --bias-average-window=1 subtracts the moving minimum itself;
// --bias-average-window=0 subtracts the utterance mean of the moving minima
// (the other plausible reading; whole utterances only).
//
// Windows and edges: a window of odd length L covers t-(L-1)/2 .. t+(L-1)/2;
// an even one (60) covers t-L/2 .. t+L/2-1 (as scipy.ndimage does).  With
// --bias-centered=false the bias windows trail: t-L+1 .. t.  Frames beyond
// the ends of the utterance are copies of its first and last frames
// (Kaldi's convention for context, scipy.ndimage's mode="nearest"): the
// median at the first frame sees x0 x0 x0 x1 x2.  For the minimum this is
// the same as clipping the window to the utterance; for the mean it weights
// the edge frames' minima more.  Utterances shorter than a window work the
// same way.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_BSC_BSC_POSTPROCESS_H_
#define LIPKIT_BSC_BSC_POSTPROCESS_H_

#include <deque>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "matrix/matrix-common.h"
#include "util/options-itf.h"

namespace lipkit {

struct BscPostprocessOptions {
  int32 median_window = 5;         ///< frames, odd; 1 turns smoothing off
  int32 bias_window = 60;          ///< frames of the moving minimum; 0: off
  int32 bias_average_window = 60;  ///< frames; 1: no averaging; 0: utterance
  bool bias_centered = true;       ///< false: windows end at the current frame
  float global_scale = 1.5f;
  float extra_scale = 2.5f;
  std::string extra_scale_names = "mouthPucker,mouthFunnel";
  std::string scales_file;  ///< lines "name factor"; multiplies
  bool clamp = true;
  float clamp_min = 0.0f, clamp_max = 1.0f;

  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Per-column scale factors for the columns named by `names`: global_scale,
/// times extra_scale for the names in extra_scale_names, times the factor
/// given in scales_file (if any).  Throws on names not in `names`.
VectorD ComputeBscScales(const BscPostprocessOptions &opts,
                         const BscNames &names);

/// The moving filters of the post-processing.
enum class MovingFilterKind { kMedian, kMinimum, kMean };

/// Window extent of a moving filter: frames t-back .. t+ahead.
struct WindowExtent {
  int32 back = 0, ahead = 0;
};
/// Centred extent of a window of `length` frames (see the header comment).
WindowExtent CenteredWindow(int32 length);
/// Trailing extent: t-length+1 .. t.
WindowExtent TrailingWindow(int32 length);

/// Moving median / minimum / mean of each column over `extent`, with edge
/// frames repeated beyond the ends.  `out` may not alias `in`.
void MovingMedian(const MatrixF &in, WindowExtent extent, MatrixF *out);
void MovingMinimum(const MatrixF &in, WindowExtent extent, MatrixF *out);
void MovingMean(const MatrixF &in, WindowExtent extent, MatrixF *out);

/// Whole-utterance post-processing.  `scales` has one factor per column
/// (from ComputeBscScales); in is T x D, out is T x D.
void PostprocessBsc(const BscPostprocessOptions &opts, const VectorD &scales,
                    const MatrixF &in, MatrixF *out);

/// The same post-processing one frame at a time.  Frame t comes out once
/// frame t + Delay() has gone in (or at InputFinished()); the numbers are
/// exactly those of PostprocessBsc on the whole utterance.  Needs
/// bias_average_window != 0.
class OnlineBscPostprocessor {
 public:
  OnlineBscPostprocessor(const BscPostprocessOptions &opts,
                         const VectorD &scales);
  /// Look-ahead in frames: the median's, the minimum's and the mean's.
  int32 Delay() const { return delay_; }
  /// One input frame of dimension scales.size().
  void AcceptFrame(const VectorF &frame);
  /// Ends the utterance: the remaining frames become ready.
  void InputFinished();
  /// Frames ready to be taken.
  int32 NumFramesReady() const { return static_cast<int32>(ready_.size()); }
  /// Takes the oldest ready frame; false when none is ready.
  bool GetFrame(VectorF *frame);
  /// Forgets the utterance (ready frames included) to start another.
  void Reset();

 private:
  // One moving filter with edge repetition; holds the frames its windows
  // still need.
  class Stage {
   public:
    Stage(MovingFilterKind kind, WindowExtent extent)
        : kind_(kind), extent_(extent) {}
    void Accept(const VectorF &frame, std::deque<VectorF> *out);
    void Finish(std::deque<VectorF> *out);
    void Reset();

   private:
    void Emit(std::deque<VectorF> *out);
    MovingFilterKind kind_;
    WindowExtent extent_;
    std::deque<VectorF> buf_;  // frames first_ .. num_in_-1
    int64 first_ = 0, num_in_ = 0, num_out_ = 0;
    bool finished_ = false;
  };
  void Combine();

  BscPostprocessOptions opts_;
  VectorD scales_;
  int32 delay_ = 0;
  Stage median_, minimum_, mean_;
  std::deque<VectorF> smoothed_;  // median output waiting for its bias
  std::deque<VectorF> minima_;    // minimum output, input of the mean
  std::deque<VectorF> bias_;      // mean output
  std::deque<VectorF> ready_;
};

}  // namespace lipkit

#endif  // LIPKIT_BSC_BSC_POSTPROCESS_H_
