// feat/feature-mfcc.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-mfcc.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"
#include "util/option-ranges.h"
#include "feat/kaldi-sums.h"

namespace lipkit {

void MfccOptions::Register(OptionsItf *opts) {
  frame_opts.Register(opts);
  mel_opts.Register(opts);
  opts->Register("num-ceps", &num_ceps,
                 "Number of cepstra in MFCC computation (including C0)");
  opts->Register("use-energy", &use_energy,
                 "Use energy (not C0) in MFCC computation");
  opts->Register("energy-floor", &energy_floor,
                 "Floor on energy (absolute, not relative) in MFCC "
                 "computation. Only makes a difference if --use-energy=true;"
                 " only necessary if --dither=0.0.  Suggested values: 0.1 "
                 "or 1.0");
  opts->Register("raw-energy", &raw_energy,
                 "If true, compute energy before preemphasis and windowing");
  opts->Register("cepstral-lifter", &cepstral_lifter,
                 "Constant that controls scaling of MFCCs");
  opts->Register("htk-compat", &htk_compat,
                 "If true, put energy or C0 last and use a factor of "
                 "sqrt(2) on C0.  Warning: not sufficient to get HTK "
                 "compatible features (need to change other parameters).");
}

void MfccOptions::Validate() const {
  frame_opts.Validate();
  mel_opts.Validate();
  if (num_ceps < 1 || num_ceps > mel_opts.num_bins)
    LK_ERR << "--num-ceps=" << num_ceps << " must be in [1, --num-mel-bins="
           << mel_opts.num_bins << "]";
  if (energy_floor < 0.0f)
    LK_ERR << "--energy-floor must be >= 0, got " << energy_floor;
  CheckRealOption("energy-floor", energy_floor, 0.0, 1.0e30);
  CheckRealOption("cepstral-lifter", cepstral_lifter, 0.0, 1.0e4);
}

std::string MfccOptions::ToString() const {
  std::ostringstream os;
  os << frame_opts.ToString() << ' ' << mel_opts.ToString()
     << " --num-ceps=" << num_ceps
     << " --use-energy=" << (use_energy ? "true" : "false")
     << " --energy-floor=" << energy_floor
     << " --raw-energy=" << (raw_energy ? "true" : "false")
     << " --cepstral-lifter=" << cepstral_lifter
     << " --htk-compat=" << (htk_compat ? "true" : "false");
  return os.str();
}

MfccComputer::MfccComputer(const MfccOptions &opts)
    : opts_(opts),
      log_energy_floor_(opts.energy_floor > 0.0f ? std::log(opts.energy_floor)
                                                 : 0.0f),
      mel_banks_((opts.Validate(), opts.mel_opts), opts.frame_opts),
      fft_(opts.frame_opts.PaddedWindowSize()),
      dct_(ComputeDctMatrix(opts.num_ceps, opts.mel_opts.num_bins)),
      power_(opts.frame_opts.PaddedWindowSize() / 2 + 1),
      mel_(opts.mel_opts.num_bins) {
  if (opts_.cepstral_lifter != 0.0f)
    lifter_ = ComputeLifterCoeffs(opts_.cepstral_lifter, opts_.num_ceps);
}

void MfccComputer::Compute(float raw_log_energy, float *feature) {
  float *frame = fft_.Input();
  const int32 padded = fft_.Size();
  float log_energy = raw_log_energy;
  if (opts_.use_energy && !opts_.raw_energy) {
    log_energy = std::log(std::max(KaldiDot(frame, frame, padded),
                                   std::numeric_limits<float>::epsilon()));
  }
  fft_.PowerSpectrum(power_.data());
  mel_banks_.Compute(power_.data(), mel_.data());
  const int32 num_bins = mel_banks_.NumBins(), num_ceps = opts_.num_ceps;
  const float eps = std::numeric_limits<float>::epsilon();
  for (int32 i = 0; i < num_bins; i++) mel_[i] = std::log(std::max(mel_[i], eps));
  KaldiMatVec(dct_.data(), num_ceps, num_bins, mel_.data(), feature);
  if (!lifter_.empty())
    for (int32 k = 0; k < num_ceps; k++) feature[k] *= lifter_[k];
  if (opts_.use_energy) {
    if (opts_.energy_floor > 0.0f && log_energy < log_energy_floor_)
      log_energy = log_energy_floor_;
    feature[0] = log_energy;
  }
  if (opts_.htk_compat) {
    float energy = feature[0];
    for (int32 i = 0; i + 1 < num_ceps; i++) feature[i] = feature[i + 1];
    // Removes the sqrt(2) scale of the orthonormal C0, as HTK defines it.
    if (!opts_.use_energy) energy *= static_cast<float>(M_SQRT2);
    feature[num_ceps - 1] = energy;
  }
}

}  // namespace lipkit
