// online/online-lipsync.h -- live lip sync from a regressor directory:
// samples in, post-processed blendshape coefficients out, with a stated,
// bounded delay.
//
// A regressor directory (nnet-regress's, as egs/synth/s5/run.sh writes it)
// holds final.nnet (filterbanks to BSCs), fbank.conf (compute-lmfb's
// options), target_names.txt (the output columns) and, where the recipe
// tuned it, postprocess.conf (bsc-postprocess's options).  OnlineLipSync
// runs the same three stages as
//   compute-lmfb --config=fbank.conf | nnet-forward final.nnet |
//   bsc-postprocess --config=postprocess.conf
// as the samples arrive: OnlineFbank, OnlineNnetForward and
// OnlineBscPostprocessor.  With causal_bias (the default) the bias windows
// trail the frame (bsc-postprocess --bias-centered=false), so the delay is
// the median's half window plus the network's right context.
//
// Look-ahead: output frame t (the instant t / frame-rate) needs the audio
// up to FrameStart(t + R) + frame length, R = the network's right context
// plus the post-processing's delay, in frames; LookAheadMs() says it in
// milliseconds (resampling adds the resampler's own few milliseconds).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_ONLINE_ONLINE_LIPSYNC_H_
#define LIPKIT_ONLINE_ONLINE_LIPSYNC_H_

#include <memory>
#include <string>
#include <vector>

#include "base/types.h"
#include "bsc/bsc-names.h"
#include "bsc/bsc-postprocess.h"
#include "feat/feature-fbank.h"
#include "matrix/matrix-common.h"
#include "nnet/nnet-nnet.h"
#include "online/online-feature.h"
#include "online/online-nnet.h"
#include "util/options-itf.h"

namespace lipkit {

struct OnlineLipSyncOptions {
  bool postprocess = true;  ///< false: the network's output as it is
  /// bsc-postprocess options; empty: <dir>/postprocess.conf if there is one,
  /// else bsc-postprocess's defaults.
  std::string postprocess_config;
  /// Trailing bias windows (bsc-postprocess --bias-centered=false) whatever
  /// the config says, so the bias adds no delay.
  bool causal_bias = true;
  /// Run the network with int8 weights and activations (nnet-int8.h).
  bool int8 = false;
  /// Feature frames given to the network at a time (Kaldi online2's
  /// frames-per-chunk): more frames per product run faster and add
  /// frames_per_chunk - 1 frames to the look-ahead.
  int32 frames_per_chunk = 1;
  void Register(OptionsItf *opts);
};

/// What OnlineLipSync needs from a regressor directory, read once and
/// shared by any number of streams (one per voice or avatar).
class LipSyncModel {
 public:
  /// Reads <dir>/final.nnet, fbank.conf, target_names.txt and the
  /// post-processing options; errors name the file.
  LipSyncModel(const std::string &dir, const OnlineLipSyncOptions &opts);
  const Nnet<BaseFloat> &GetNnet() const { return nnet_; }
  /// The int8 form of the network, or null (OnlineLipSyncOptions::int8).
  const Int8Nnet *GetInt8Nnet() const { return int8_.get(); }
  const FbankOptions &GetFbankOptions() const { return fbank_opts_; }
  const BscPostprocessOptions &GetPostprocessOptions() const { return pp_opts_; }
  const BscNames &Names() const { return names_; }
  const VectorD &Scales() const { return scales_; }
  bool Postprocess() const { return postprocess_; }
  int32 FramesPerChunk() const { return frames_per_chunk_; }
  /// Video frames per second of the output (fbank.conf's --frame-rate).
  double FrameRate() const;
  /// Where the post-processing options came from ("" for the defaults).
  const std::string &PostprocessSource() const { return pp_source_; }

 private:
  Nnet<BaseFloat> nnet_;
  std::unique_ptr<Int8Nnet> int8_;
  FbankOptions fbank_opts_;
  BscPostprocessOptions pp_opts_;
  BscNames names_;
  VectorD scales_;
  bool postprocess_;
  int32 frames_per_chunk_;
  std::string pp_source_;
};

class OnlineLipSync {
 public:
  /// The model is not owned and must outlive this object.
  explicit OnlineLipSync(const LipSyncModel *model);
  /// Samples in the int16 range at sampling_rate Hz (resampled if it is
  /// not the model's rate).  Runs everything that can run now.
  void AcceptWaveform(float sampling_rate, const float *samples, int64 n);
  /// No more samples: the remaining frames become ready.
  void InputFinished();
  bool IsInputFinished() const { return finished_; }
  /// Output frames ready so far (they never change once ready).
  int64 NumFramesReady() const { return num_ready_; }
  /// Frame t (first kept <= t < NumFramesReady()): Dim() values.
  void GetFrame(int64 t, VectorF *frame) const;
  /// Frees the frames before t.
  void DiscardFramesBefore(int64 t);
  int32 Dim() const { return model_->Names().Dim(); }
  const BscNames &Names() const { return model_->Names(); }
  double FrameRate() const { return model_->FrameRate(); }
  /// Output delay in frames: the network's right context plus the
  /// post-processing's, plus frames_per_chunk - 1.
  int32 DelayFrames() const;
  int32 NetworkRightContext() const { return nnet_.RightContext(); }
  int32 PostprocessDelay() const { return pp_ ? pp_->Delay() : 0; }
  /// The algorithmic look-ahead in milliseconds (see the header comment).
  double LookAheadMs() const;
  /// Forgets the utterance to start another.
  void Reset();

 private:
  // Runs the network on the new feature frames (at least frames_per_chunk
  // of them, unless at_end).
  void Pump(bool at_end);
  void Store(const MatrixF &rows);

  const LipSyncModel *model_;
  OnlineFbank fbank_;
  OnlineNnetForward nnet_;
  std::unique_ptr<OnlineBscPostprocessor> pp_;
  int64 num_feats_used_ = 0;
  bool finished_ = false;
  std::vector<float> frames_;  // frames [frames_offset_, num_ready_)
  int64 frames_offset_ = 0, num_ready_ = 0;
  MatrixF feats_, net_out_;
};

}  // namespace lipkit

#endif  // LIPKIT_ONLINE_ONLINE_LIPSYNC_H_
