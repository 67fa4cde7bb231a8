// feat/feature-mfcc.h -- MFCC features (Kaldi's compute-mfcc-feats numbers).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_MFCC_H_
#define LIPKIT_FEAT_FEATURE_MFCC_H_

#include <string>
#include <vector>

#include "feat/feature-common.h"
#include "feat/feature-window.h"
#include "feat/mel-computations.h"
#include "feat/real-fft.h"

namespace lipkit {

/// MFCC options: Kaldi's MfccOptions, names and defaults.
struct MfccOptions {
  FrameExtractionOptions frame_opts;
  MelBanksOptions mel_opts{23};
  int32 num_ceps = 13;           ///< including C0
  bool use_energy = true;        ///< C0 replaced by log energy
  float energy_floor = 0.0f;
  bool raw_energy = true;
  float cepstral_lifter = 22.0f;  ///< 0 disables liftering
  bool htk_compat = false;

  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Computes num_ceps cepstra per frame.
class MfccComputer : public FrameFeatureComputer {
 public:
  explicit MfccComputer(const MfccOptions &opts);
  const FrameExtractionOptions &GetFrameOptions() const override {
    return opts_.frame_opts;
  }
  int32 Dim() const override { return opts_.num_ceps; }
  bool NeedRawLogEnergy() const override {
    return opts_.use_energy && opts_.raw_energy;
  }
  float *FrameBuffer() override { return fft_.Input(); }
  void Compute(float raw_log_energy, float *feature) override;

 private:
  MfccOptions opts_;
  float log_energy_floor_;
  MelBanks mel_banks_;
  RealFft fft_;
  std::vector<float> dct_;     // num_ceps x num_bins
  std::vector<float> lifter_;  // empty if no liftering
  std::vector<float> power_, mel_;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_MFCC_H_
