// feat/real-fft.h -- power spectrum of a real frame.
//
// Kaldi's features are float throughout, and its FFT's rounding shows in
// bins far below a frame's peak (differences of 1e-3 after the log, more
// after the DCT of MFCCs).  To equal Kaldi's numbers to 1e-4, frames whose
// size is a power of two go through the same arithmetic as Kaldi: a
// split-radix complex FFT of n/2 points (Duhamel and Hollmann's algorithm,
// in the in-place form published by Malvar, with float twiddle tables) and
// the split of its result into the real spectrum with twiddles made by
// repeated multiplication in float.  Other sizes use FFTW3 (single
// precision) for the complex FFT, followed by the same split.
// KaldiFft::kFftw selects FFTW for every size (faster, equally accurate,
// but not Kaldi's rounding).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_REAL_FFT_H_
#define LIPKIT_FEAT_REAL_FFT_H_

#include <vector>

#include "base/types.h"

namespace lipkit {

/// Which complex FFT RealFft uses for power-of-two sizes.
enum class FftEngine { kKaldiSplitRadix, kFftw };

/// Real FFT of a fixed even size n >= 2.  Not copyable; one per thread.
class RealFft {
 public:
  explicit RealFft(int32 n, FftEngine engine = FftEngine::kKaldiSplitRadix);
  ~RealFft();
  RealFft(const RealFft &) = delete;
  RealFft &operator=(const RealFft &) = delete;

  int32 Size() const { return n_; }
  /// The n-sample input buffer: write the frame here.
  float *Input() { return in_; }
  /// Transforms Input() and writes |X_k|^2 for k = 0 .. n/2 into power
  /// (n/2 + 1 values).  Input() is left unspecified.
  void PowerSpectrum(float *power);

 private:
  void SplitRadix(float *xr, float *xi, int32 logn) const;
  int32 n_;
  bool split_radix_;
  int32 logn_ = 0;               // log2(n/2) for the split radix
  std::vector<std::vector<float>> tables_;  // per level >= 4
  std::vector<int32> bitrev_;
  std::vector<float> twiddle_;  // w^k, k = 1 .. n/4, as Kaldi's recurrence makes them
  std::vector<float> work_re_, work_im_;  // split radix, bit-reversed
  std::vector<float> re_, im_;            // B_k in natural order
  float *in_;
  float *out_;  // FFTW: n/2 complex values
  void *plan_ = nullptr;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_REAL_FFT_H_
