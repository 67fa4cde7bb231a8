// feat/feature-window.h -- framing, window functions and the per-frame
// processing (dither, DC removal, energy, pre-emphasis, windowing) shared by
// the filterbank and MFCC front ends.  Numbers follow Kaldi's
// feature-window.cc, so features match Kaldi's within float rounding.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_WINDOW_H_
#define LIPKIT_FEAT_FEATURE_WINDOW_H_

#include <random>
#include <string>
#include <vector>

#include "base/types.h"
#include "util/options-itf.h"

namespace lipkit {

/// Options for cutting a waveform into frames (Kaldi's names and defaults).
struct FrameExtractionOptions {
  float samp_freq = 16000.0f;     ///< Hz
  float frame_shift_ms = 10.0f;   ///< ms, truncated to whole samples
  float frame_length_ms = 25.0f;  ///< ms, truncated to whole samples
  float dither = 1.0f;            ///< Gaussian noise stddev (int16 units)
  int32 seed = 0;                 ///< seed of the dither noise
  float preemph_coeff = 0.97f;
  bool remove_dc_offset = true;
  std::string window_type = "povey";
  bool round_to_power_of_two = true;
  float blackman_coeff = 0.42f;
  bool snip_edges = true;
  /// If > 0, frames at exactly this rate: frame t starts at sample
  /// round(t * samp_freq / frame_rate); overrides frame_shift_ms.
  float frame_rate = 0.0f;
  int32 max_feature_vectors = -1;  ///< accepted for Kaldi compatibility

  void Register(OptionsItf *opts);
  /// Throws lipkit::Error explaining what is wrong.
  void Validate() const;
  std::string ToString() const;

  /// Frame shift in samples (truncated, as Kaldi does).
  int32 WindowShift() const {
    return static_cast<int32>(samp_freq * 0.001 * frame_shift_ms);
  }
  /// Frame length in samples (truncated, as Kaldi does).
  int32 WindowSize() const {
    return static_cast<int32>(samp_freq * 0.001 * frame_length_ms);
  }
  /// FFT size: WindowSize(), rounded up to a power of two if asked.
  int32 PaddedWindowSize() const;
};

/// Smallest power of two >= n (n >= 1).
int32 RoundUpToNearestPowerOfTwo(int32 n);

/// The window function of a frame (length opts.WindowSize()):
/// povey, hamming, hanning, rectangular, sine or blackman.
std::vector<float> MakeWindowFunction(const FrameExtractionOptions &opts);

/// Frame arithmetic: where frames start and how many a signal has.
/// With snip_edges, frame t covers [Start(t), Start(t) + length) and only
/// frames that fit in the signal are kept.  Without it, frame t is centred
/// on (t + 1/2) shifts and the signal is reflected at both ends, so there
/// are about N / shift frames.  With frame_rate > 0 the shift is the exact
/// rational number samp_freq / frame_rate instead of a truncated integer.
class FrameGeometry {
 public:
  explicit FrameGeometry(const FrameExtractionOptions &opts);
  /// First sample of frame t (may be negative without snip_edges).
  int64 FrameStart(int64 t) const;
  /// Number of frames of a signal of num_samples samples.
  int64 NumFrames(int64 num_samples) const;
  int32 FrameLength() const { return length_; }

 private:
  /// round(t * shift) for the exact shift; `half` adds half a shift.
  int64 ShiftedSample(int64 t, bool half) const;
  int32 length_;
  int32 shift_;         // integer shift (frame_rate == 0)
  bool exact_rate_;
  bool integral_rate_;  // samp_freq and frame_rate both whole numbers
  int64 fs_int_, rate_int_;
  double fs_, rate_;
  bool snip_edges_;
};

/// Gaussian dither noise with its own seeded generator.
class DitherNoise {
 public:
  explicit DitherNoise(int32 seed) : gen_(static_cast<uint32>(seed)) {}
  /// Adds dither * N(0, 1) to each of the n samples.
  void Add(float dither, float *x, int32 n);

 private:
  std::mt19937 gen_;
  std::normal_distribution<float> normal_{0.0f, 1.0f};
};

/// Kaldi's ProcessWindow on one frame of opts.WindowSize() samples, in
/// place: dither, DC removal, raw log energy (if log_energy is non-null:
/// log(max(sum x^2, FLT_EPSILON)) after DC removal, before pre-emphasis),
/// pre-emphasis, multiplication by the window function.
void ProcessWindow(const FrameExtractionOptions &opts,
                   const std::vector<float> &window_function,
                   DitherNoise *noise, float *frame, float *log_energy);

/// Copies frame t of a signal held in memory into `frame` (length
/// geometry.FrameLength()), reflecting at the ends as Kaldi does.
/// `wave` holds samples [wave_offset, wave_offset + wave_size) of a signal of
/// num_samples samples; the frame must lie inside after reflection.
void ExtractFrame(const FrameGeometry &geometry, int64 t, const float *wave,
                  int64 wave_offset, int64 wave_size, int64 num_samples,
                  float *frame);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_WINDOW_H_
