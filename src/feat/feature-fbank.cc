// feat/feature-fbank.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-fbank.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "base/log.h"
#include "util/option-ranges.h"
#include "feat/kaldi-sums.h"

namespace lipkit {

void FbankOptions::Register(OptionsItf *opts) {
  frame_opts.Register(opts);
  mel_opts.Register(opts);
  opts->Register("use-energy", &use_energy,
                 "Add an extra dimension with energy to the FBANK output.");
  opts->Register("energy-floor", &energy_floor,
                 "Floor on energy (absolute, not relative) in FBANK "
                 "computation. Only makes a difference if --use-energy=true;"
                 " only necessary if --dither=0.0.  Suggested values: 0.1 "
                 "or 1.0");
  opts->Register("raw-energy", &raw_energy,
                 "If true, compute energy before preemphasis and windowing");
  opts->Register("htk-compat", &htk_compat,
                 "If true, put energy last.  Warning: not sufficient to get "
                 "HTK compatible features (need to change other parameters).");
  opts->Register("use-log-fbank", &use_log_fbank,
                 "If true, produce log-filterbank, else produce linear.");
  opts->Register("use-power", &use_power,
                 "If true, use power, else use magnitude.");
}

void FbankOptions::Validate() const {
  frame_opts.Validate();
  mel_opts.Validate();
  if (energy_floor < 0.0f)
    LK_ERR << "--energy-floor must be >= 0, got " << energy_floor;
  CheckRealOption("energy-floor", energy_floor, 0.0, 1.0e30);
}

std::string FbankOptions::ToString() const {
  std::ostringstream os;
  os << frame_opts.ToString() << ' ' << mel_opts.ToString()
     << " --use-energy=" << (use_energy ? "true" : "false")
     << " --energy-floor=" << energy_floor
     << " --raw-energy=" << (raw_energy ? "true" : "false")
     << " --htk-compat=" << (htk_compat ? "true" : "false")
     << " --use-log-fbank=" << (use_log_fbank ? "true" : "false")
     << " --use-power=" << (use_power ? "true" : "false");
  return os.str();
}

FbankComputer::FbankComputer(const FbankOptions &opts)
    : opts_(opts),
      log_energy_floor_(opts.energy_floor > 0.0f ? std::log(opts.energy_floor)
                                                 : 0.0f),
      mel_banks_((opts.Validate(), opts.mel_opts), opts.frame_opts),
      fft_(opts.frame_opts.PaddedWindowSize()),
      power_(opts.frame_opts.PaddedWindowSize() / 2 + 1) {}

void FbankComputer::Compute(float raw_log_energy, float *feature) {
  float *frame = fft_.Input();
  const int32 padded = fft_.Size();
  float log_energy = raw_log_energy;
  if (opts_.use_energy && !opts_.raw_energy) {
    log_energy = std::log(std::max(KaldiDot(frame, frame, padded),
                                   std::numeric_limits<float>::epsilon()));
  }
  fft_.PowerSpectrum(power_.data());
  const int32 num_spec = padded / 2 + 1;
  if (!opts_.use_power)
    for (int32 k = 0; k < num_spec; k++) power_[k] = std::sqrt(power_[k]);
  const int32 offset = (opts_.use_energy && !opts_.htk_compat) ? 1 : 0;
  float *mel = feature + offset;
  mel_banks_.Compute(power_.data(), mel);
  const int32 num_bins = mel_banks_.NumBins();
  if (opts_.use_log_fbank) {
    const float eps = std::numeric_limits<float>::epsilon();
    for (int32 i = 0; i < num_bins; i++) mel[i] = std::log(std::max(mel[i], eps));
  }
  if (opts_.use_energy) {
    if (opts_.energy_floor > 0.0f && log_energy < log_energy_floor_)
      log_energy = log_energy_floor_;
    feature[opts_.htk_compat ? num_bins : 0] = log_energy;
  }
}

}  // namespace lipkit
