// feat/mel-computations.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/mel-computations.h"


#include <cmath>
#include <sstream>

#include "base/log.h"
#include "util/option-ranges.h"
#include "feat/kaldi-sums.h"

namespace lipkit {

void MelBanksOptions::Register(OptionsItf *opts) {
  opts->Register("num-mel-bins", &num_bins,
                 "Number of triangular mel-frequency bins");
  opts->Register("low-freq", &low_freq,
                 "Low cutoff frequency for mel bins (Hz)");
  opts->Register("high-freq", &high_freq,
                 "High cutoff frequency for mel bins (Hz; if <= 0, offset "
                 "from Nyquist)");
  opts->Register("debug-mel", &debug_mel,
                 "Print out debugging information for mel bin computation");
}

void MelBanksOptions::Validate() const {
  if (num_bins < 3)
    LK_ERR << "--num-mel-bins must be at least 3, got " << num_bins;
  CheckIntOption("num-mel-bins", num_bins, 3, 4096);
  CheckRealOption("low-freq", low_freq, 0.0, 1.0e6);
  CheckRealOption("high-freq", high_freq, -1.0e6, 1.0e6);
}

std::string MelBanksOptions::ToString() const {
  std::ostringstream os;
  os << "--num-mel-bins=" << num_bins << " --low-freq=" << low_freq
     << " --high-freq=" << high_freq;
  return os.str();
}

float MelScale(float freq) { return 1127.0f * logf(1.0f + freq / 700.0f); }

float InverseMelScale(float mel) {
  return 700.0f * (expf(mel / 1127.0f) - 1.0f);
}

MelBanks::MelBanks(const MelBanksOptions &opts,
                   const FrameExtractionOptions &frame_opts)
    : htk_mode_(opts.htk_mode) {
  opts.Validate();
  const int32 num_bins = opts.num_bins;
  const float sample_freq = frame_opts.samp_freq;
  const int32 padded = frame_opts.PaddedWindowSize();
  const int32 num_fft_bins = padded / 2;
  const float nyquist = 0.5f * sample_freq;
  const float low_freq = opts.low_freq;
  const float high_freq =
      opts.high_freq > 0.0f ? opts.high_freq : nyquist + opts.high_freq;
  if (low_freq < 0.0f || low_freq >= nyquist || high_freq <= 0.0f ||
      high_freq > nyquist || high_freq <= low_freq)
    LK_ERR << "Bad values in options: --low-freq=" << low_freq
           << " --high-freq=" << opts.high_freq << " (effective "
           << high_freq << " Hz) and Nyquist " << nyquist
           << " Hz: need 0 <= low < high <= Nyquist";
  const float fft_bin_width = sample_freq / padded;
  const float mel_low = MelScale(low_freq), mel_high = MelScale(high_freq);
  const float mel_delta = (mel_high - mel_low) / (num_bins + 1);
  bins_.resize(num_bins);
  center_freqs_.resize(num_bins);
  std::vector<float> this_bin(num_fft_bins);
  for (int32 bin = 0; bin < num_bins; bin++) {
    const float left = mel_low + bin * mel_delta;
    const float center = mel_low + (bin + 1) * mel_delta;
    const float right = mel_low + (bin + 2) * mel_delta;
    center_freqs_[bin] = InverseMelScale(center);
    int32 first = -1, last = -1;
    for (int32 i = 0; i < num_fft_bins; i++) {
      const float mel = MelScale(fft_bin_width * i);
      if (mel > left && mel < right) {
        this_bin[i] = mel <= center ? (mel - left) / (center - left)
                                    : (right - mel) / (right - center);
        if (first == -1) first = i;
        last = i;
      }
    }
    if (first == -1)
      LK_ERR << "Mel bin " << bin << " of " << num_bins
             << " is empty: --num-mel-bins=" << num_bins
             << " is too large for an FFT of " << padded << " points";
    bins_[bin].first = first;
    bins_[bin].second.assign(this_bin.begin() + first,
                             this_bin.begin() + last + 1);
    // HTK's first bin drops its lowest weight; kept for comparisons.
    if (opts.htk_mode && bin == 0 && mel_low != 0.0f)
      bins_[bin].second[0] = 0.0f;
  }
  if (opts.debug_mel) {
    for (int32 bin = 0; bin < num_bins; bin++) {
      std::ostringstream os;
      for (float w : bins_[bin].second) os << ' ' << w;
      LK_LOG << "bin " << bin << ", offset = " << bins_[bin].first
             << ", vec =" << os.str();
    }
  }
}

void MelBanks::Compute(const float *spectrum, float *mel) const {
  const int32 n = NumBins();
  for (int32 i = 0; i < n; i++) {
    const float *p = spectrum + bins_[i].first;
    const float *w = bins_[i].second.data();
    const int32 size = static_cast<int32>(bins_[i].second.size());
    float energy = KaldiDot(w, p, size);
    if (htk_mode_ && energy < 1.0f) energy = 1.0f;
    mel[i] = energy;
  }
}

std::vector<float> ComputeDctMatrix(int32 num_ceps, int32 num_bins) {
  LK_ASSERT(num_ceps <= num_bins && num_ceps > 0);
  std::vector<float> m(static_cast<size_t>(num_ceps) * num_bins);
  const float n0 = std::sqrt(1.0f / num_bins);
  for (int32 j = 0; j < num_bins; j++) m[j] = n0;
  const float nk = std::sqrt(2.0f / num_bins);
  for (int32 k = 1; k < num_ceps; k++)
    for (int32 n = 0; n < num_bins; n++)
      m[static_cast<size_t>(k) * num_bins + n] = static_cast<float>(
          nk * std::cos(M_PI / num_bins * (n + 0.5) * k));
  return m;
}

std::vector<float> ComputeLifterCoeffs(float q, int32 num_ceps) {
  std::vector<float> c(num_ceps);
  for (int32 i = 0; i < num_ceps; i++)
    c[i] = static_cast<float>(1.0 + 0.5 * q * std::sin(M_PI * i / q));
  return c;
}

}  // namespace lipkit
