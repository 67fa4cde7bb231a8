// online/online-feature.h -- filterbank features computed as the samples
// arrive (Kaldi's OnlineGenericBaseFeature): no earlier frame is ever
// recomputed, and once the input is finished the frames are exactly those
// of compute-lmfb on the whole signal (the same framing, window, dither
// sequence and FFT), for any way of cutting the input into pieces.
//
// Input at another sample rate than the features' is converted on the fly
// by libsoxr with the settings of compute-lmfb --resample=true; the total
// length is made round(n * out / in) at the end, as for a file.
//
// Frame t (with --snip-edges=true) covers samples [FrameStart(t),
// FrameStart(t) + length) and is ready as soon as its last sample has
// arrived; with --snip-edges=false the frames that reach past the end are
// made at InputFinished(), when the reflection is known.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_ONLINE_ONLINE_FEATURE_H_
#define LIPKIT_ONLINE_ONLINE_FEATURE_H_

#include <memory>
#include <vector>

#include "base/types.h"
#include "feat/feature-fbank.h"
#include "feat/feature-window.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Streaming sample-rate conversion (libsoxr, compute-lmfb's settings).
class OnlineResampler {
 public:
  OnlineResampler(double in_rate, double out_rate);
  ~OnlineResampler();
  OnlineResampler(const OnlineResampler &) = delete;
  OnlineResampler &operator=(const OnlineResampler &) = delete;
  /// Converts n input samples; appends what comes out to *out.
  void Accept(const float *in, int64 n, std::vector<float> *out);
  /// Flushes the filter; the total output becomes round(n * out / in).
  void Finish(std::vector<float> *out);

 private:
  void *soxr_;
  double in_rate_, out_rate_;
  int64 num_in_ = 0, num_out_ = 0;
};

class OnlineFbank {
 public:
  explicit OnlineFbank(const FbankOptions &opts);
  int32 Dim() const { return computer_.Dim(); }
  const FbankOptions &Options() const { return opts_; }
  /// Samples in the int16 range (as Kaldi's waveforms), at sampling_rate
  /// Hz.  Another rate than the features' is resampled; the rate must not
  /// change within an utterance.  Throws after InputFinished().
  void AcceptWaveform(float sampling_rate, const float *samples, int64 n);
  /// No more samples: the last frames become ready.
  void InputFinished();
  bool IsLastFrame(int64 t) const {
    return input_finished_ && t + 1 == NumFramesReady();
  }
  int64 NumFramesReady() const { return num_ready_; }
  /// Frame t < NumFramesReady(), not yet discarded.
  void GetFrame(int64 t, float *row) const;
  /// Frames [first, n) as a matrix (n - first rows).
  void GetFrames(int64 first, int64 n, MatrixF *out) const;
  /// Frees the frames before t (GetFrame of them is then an error).
  void DiscardFramesBefore(int64 t);
  /// Samples (at the features' rate) that have arrived so far.
  int64 NumSamplesReceived() const { return num_samples_; }
  /// Forgets the utterance to start another one.
  void Reset();

 private:
  void AppendSamples(const float *x, int64 n);
  void ComputeReadyFrames();

  FbankOptions opts_;
  FbankComputer computer_;
  FrameGeometry geometry_;
  std::vector<float> window_;
  std::unique_ptr<DitherNoise> noise_;
  std::unique_ptr<OnlineResampler> resampler_;
  float input_rate_ = 0.0f;
  std::vector<float> wave_;  // samples [wave_offset_, wave_offset_ + size)
  int64 wave_offset_ = 0, num_samples_ = 0;
  bool input_finished_ = false;
  // Frames [frames_offset_, num_ready_), Dim() floats each, row-major.
  std::vector<float> frames_;
  int64 frames_offset_ = 0, num_ready_ = 0;
  std::vector<float> resampled_;
};

}  // namespace lipkit

#endif  // LIPKIT_ONLINE_ONLINE_FEATURE_H_
