// feat/resample.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/resample.h"

#include <soxr.h>

#include <algorithm>
#include <cmath>

#include "base/log.h"

namespace lipkit {

int64 ResampledLength(int64 num_in, double in_rate, double out_rate) {
  return static_cast<int64>(std::floor(num_in * out_rate / in_rate + 0.5));
}

ResamplingSource::ResamplingSource(SampleSource *input, double in_rate,
                                   double out_rate)
    : input_(input), in_buf_(8192) {
  if (!(in_rate > 0.0) || !(out_rate > 0.0))
    LK_ERR << "Cannot resample from " << in_rate << " Hz to " << out_rate
           << " Hz";
  soxr_error_t error = nullptr;
  soxr_io_spec_t io = soxr_io_spec(SOXR_FLOAT32_I, SOXR_FLOAT32_I);
  soxr_quality_spec_t quality = soxr_quality_spec(SOXR_HQ, 0);
  soxr_runtime_spec_t runtime = soxr_runtime_spec(1);  // one thread
  soxr_ = soxr_create(in_rate, out_rate, 1, &error, &io, &quality, &runtime);
  if (error != nullptr || soxr_ == nullptr)
    LK_ERR << "libsoxr cannot resample " << in_rate << " Hz to " << out_rate
           << " Hz: " << (error ? error : "unknown error");
  const int64 n = input->NumSamples();
  num_out_ = n < 0 ? -1 : ResampledLength(n, in_rate, out_rate);
}

ResamplingSource::~ResamplingSource() {
  soxr_delete(static_cast<soxr_t>(soxr_));
}

int64 ResamplingSource::Read(float *buf, int64 max) {
  soxr_t s = static_cast<soxr_t>(soxr_);
  if (num_out_ >= 0) max = std::min(max, num_out_ - produced_);
  int64 got = 0;
  while (got < max && !flushed_) {
    if (in_pos_ == in_len_ && !input_done_) {
      in_len_ = static_cast<size_t>(input_->Read(in_buf_.data(), in_buf_.size()));
      in_pos_ = 0;
      if (in_len_ == 0) input_done_ = true;
    }
    size_t idone = 0, odone = 0;
    soxr_error_t error;
    if (in_pos_ < in_len_)
      error = soxr_process(s, in_buf_.data() + in_pos_, in_len_ - in_pos_,
                           &idone, buf + got, max - got, &odone);
    else  // end of input: flush what the filter still holds
      error = soxr_process(s, nullptr, 0, nullptr, buf + got, max - got, &odone);
    if (error != nullptr) LK_ERR << "libsoxr error: " << error;
    in_pos_ += idone;
    got += static_cast<int64>(odone);
    if (input_done_ && in_pos_ == in_len_ && odone == 0) flushed_ = true;
  }
  // libsoxr gives round(n * out / in) samples; should it ever give fewer,
  // pad with zeros so the promised length (and the frame count) holds.
  if (flushed_ && num_out_ >= 0 && got < max) {
    std::fill(buf + got, buf + max, 0.0f);
    got = max;
  }
  produced_ += got;
  return got;
}

std::vector<float> Resample(const float *x, int64 n, double in_rate,
                            double out_rate) {
  VectorSampleSource src(x, n);
  ResamplingSource r(&src, in_rate, out_rate);
  std::vector<float> out(r.NumSamples());
  int64 pos = 0, got;
  while (pos < static_cast<int64>(out.size()) &&
         (got = r.Read(out.data() + pos, out.size() - pos)) > 0)
    pos += got;
  return out;
}

}  // namespace lipkit
