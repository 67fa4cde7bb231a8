// feat/resample.h -- sample-rate conversion through libsoxr (the SoX
// resampler library: Debian's libsoxr, band-limited, high quality, fast,
// and streaming, so a long recording is converted block by block).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_RESAMPLE_H_
#define LIPKIT_FEAT_RESAMPLE_H_

#include <vector>

#include "base/types.h"
#include "feat/feature-common.h"

namespace lipkit {

/// Number of output samples for num_in input samples:
/// round(num_in * out_rate / in_rate), what libsoxr produces when flushed.
int64 ResampledLength(int64 num_in, double in_rate, double out_rate);

/// A SampleSource that resamples another one (not owned) from in_rate to
/// out_rate with libsoxr's high-quality setting (passband to 0.91 of the
/// lower Nyquist, 20-bit stopband attenuation).  Gives exactly
/// ResampledLength() samples when the input length is known.
class ResamplingSource : public SampleSource {
 public:
  ResamplingSource(SampleSource *input, double in_rate, double out_rate);
  ~ResamplingSource() override;
  ResamplingSource(const ResamplingSource &) = delete;
  ResamplingSource &operator=(const ResamplingSource &) = delete;
  int64 NumSamples() const override { return num_out_; }
  int64 Read(float *buf, int64 max) override;

 private:
  SampleSource *input_;
  void *soxr_;
  int64 num_out_;       // -1 if unknown
  int64 produced_ = 0;  // samples handed out
  bool input_done_ = false, flushed_ = false;
  std::vector<float> in_buf_;
  size_t in_pos_ = 0, in_len_ = 0;
};

/// Resamples a whole signal held in memory.
std::vector<float> Resample(const float *x, int64 n, double in_rate,
                            double out_rate);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_RESAMPLE_H_
