// feat/feature-fbank.h -- log mel filterbank features (Kaldi's
// compute-fbank-feats numbers).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_FBANK_H_
#define LIPKIT_FEAT_FEATURE_FBANK_H_

#include <memory>
#include <string>
#include <vector>

#include "feat/feature-common.h"
#include "feat/feature-window.h"
#include "feat/mel-computations.h"
#include "feat/real-fft.h"

namespace lipkit {

/// Filterbank options: Kaldi's FbankOptions, names and defaults.
struct FbankOptions {
  FrameExtractionOptions frame_opts;
  MelBanksOptions mel_opts{23};
  bool use_energy = false;    ///< add log energy as an extra coefficient
  float energy_floor = 0.0f;  ///< floor on energy (absolute, not log)
  bool raw_energy = true;     ///< energy before pre-emphasis and window
  bool htk_compat = false;    ///< energy last instead of first
  bool use_log_fbank = true;  ///< log of the mel energies
  bool use_power = true;      ///< power (not magnitude) spectrum

  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

/// Computes one filterbank vector per frame: Dim() = num_bins (+1 with
/// use_energy).
class FbankComputer : public FrameFeatureComputer {
 public:
  explicit FbankComputer(const FbankOptions &opts);
  const FrameExtractionOptions &GetFrameOptions() const override {
    return opts_.frame_opts;
  }
  int32 Dim() const override {
    return opts_.mel_opts.num_bins + (opts_.use_energy ? 1 : 0);
  }
  bool NeedRawLogEnergy() const override {
    return opts_.use_energy && opts_.raw_energy;
  }
  float *FrameBuffer() override { return fft_.Input(); }
  void Compute(float raw_log_energy, float *feature) override;
  const MelBanks &GetMelBanks() const { return mel_banks_; }

 private:
  FbankOptions opts_;
  float log_energy_floor_;
  MelBanks mel_banks_;  // made once per configuration
  RealFft fft_;
  std::vector<float> power_;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_FBANK_H_
