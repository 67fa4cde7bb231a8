// feat/mel-computations.h -- triangular mel filterbanks, the DCT and the
// cepstral lifter, computed as Kaldi's mel-computations.cc computes them.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_MEL_COMPUTATIONS_H_
#define LIPKIT_FEAT_MEL_COMPUTATIONS_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "feat/feature-window.h"
#include "util/options-itf.h"

namespace lipkit {

/// Mel filterbank options (Kaldi's names and defaults).  VTLN warping is
/// not supported.
struct MelBanksOptions {
  int32 num_bins = 25;       ///< number of triangular bins
  float low_freq = 20.0f;    ///< Hz
  float high_freq = 0.0f;    ///< Hz; <= 0 means offset from Nyquist
  /// Replicates HTK's first-bin quirk and floor (not a command-line option,
  /// as in Kaldi).
  bool htk_mode = false;
  bool debug_mel = false;    ///< print the bins when they are made

  explicit MelBanksOptions(int32 bins = 25) : num_bins(bins) {}
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Mel scale as Kaldi computes it, in float: 1127 ln(1 + f / 700).
float MelScale(float freq);
float InverseMelScale(float mel);

/// Triangular filters over the FFT bins 0 .. padded/2 - 1, stored sparsely
/// (first nonzero bin and the weights from there).  Built once per
/// configuration.
class MelBanks {
 public:
  MelBanks(const MelBanksOptions &opts,
           const FrameExtractionOptions &frame_opts);
  int32 NumBins() const { return static_cast<int32>(bins_.size()); }
  /// mel[i] = sum_k weight_i(k) * spectrum[k]; spectrum has at least
  /// padded/2 entries; with htk_mode energies are floored at 1.
  void Compute(const float *spectrum, float *mel) const;
  /// Centre frequency of each bin (Hz).
  const std::vector<float> &CenterFreqs() const { return center_freqs_; }
  /// Bin i: first FFT bin and its weights.
  const std::pair<int32, std::vector<float>> &Bin(int32 i) const {
    return bins_[i];
  }

 private:
  std::vector<std::pair<int32, std::vector<float>>> bins_;
  std::vector<float> center_freqs_;
  bool htk_mode_;
};

/// The first num_ceps rows of the orthonormal DCT-II of size num_bins,
/// row-major (num_ceps x num_bins), as Kaldi's ComputeDctMatrix.
std::vector<float> ComputeDctMatrix(int32 num_ceps, int32 num_bins);

/// Kaldi's cepstral lifter: 1 + Q/2 sin(pi i / Q), i = 0 .. num_ceps - 1.
std::vector<float> ComputeLifterCoeffs(float q, int32 num_ceps);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_MEL_COMPUTATIONS_H_
