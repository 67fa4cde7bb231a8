// feat/feature-common.h -- the frame-by-frame feature computer interface and
// the streaming extractor that cuts a waveform into frames as blocks of
// samples arrive, so that memory does not grow with the length of a file.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_FEATURE_COMMON_H_
#define LIPKIT_FEAT_FEATURE_COMMON_H_

#include <functional>
#include <memory>
#include <vector>

#include "base/types.h"
#include "feat/feature-window.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Turns one extracted frame into one feature vector (filterbank, MFCC).
class FrameFeatureComputer {
 public:
  virtual ~FrameFeatureComputer() {}
  virtual const FrameExtractionOptions &GetFrameOptions() const = 0;
  /// Feature dimension.
  virtual int32 Dim() const = 0;
  /// Whether Compute() needs the log energy before windowing.
  virtual bool NeedRawLogEnergy() const = 0;
  /// Buffer of PaddedWindowSize() floats the frame is written into; the
  /// first WindowSize() are the processed frame, the rest must be zero.
  virtual float *FrameBuffer() = 0;
  /// Computes the features of the frame in FrameBuffer() into feature
  /// (Dim() floats).  FrameBuffer() is left unspecified.
  virtual void Compute(float raw_log_energy, float *feature) = 0;
};

/// A source of mono samples (int16 range) in blocks.
class SampleSource {
 public:
  virtual ~SampleSource() {}
  /// Total number of samples, or -1 if unknown until the end (pipes).
  virtual int64 NumSamples() const = 0;
  /// Reads up to max samples; returns how many (0 at the end).
  virtual int64 Read(float *buf, int64 max) = 0;
};

/// A SampleSource over samples held in memory (tests, segments).
class VectorSampleSource : public SampleSource {
 public:
  VectorSampleSource(const float *data, int64 n) : data_(data), n_(n) {}
  int64 NumSamples() const override { return n_; }
  int64 Read(float *buf, int64 max) override;

 private:
  const float *data_;
  int64 n_, pos_ = 0;
};

/// Computes the features of a whole signal frame by frame, reading the
/// samples in blocks and holding only about one block plus one frame.
class StreamingFeatureExtractor {
 public:
  /// The computer is not owned and must outlive this object.
  explicit StreamingFeatureExtractor(FrameFeatureComputer *computer,
                                     int64 block_size = 16384);
  /// The number of frames a signal of num_samples samples gives.
  int64 NumFrames(int64 num_samples) const {
    return geometry_.NumFrames(num_samples);
  }
  /// Reads the whole source and calls `row` for each frame in order with a
  /// pointer to Dim() floats (valid during the call only).  If the source's
  /// length is unknown, the samples are first read into memory.  Returns
  /// the number of frames.  `num_frames_known`, if given, is called once
  /// with the frame count before the first row.
  int64 Run(SampleSource *source,
            const std::function<void(int64 num_frames)> &num_frames_known,
            const std::function<void(const float *row)> &row);
  /// Number of samples of the signal of the last Run().
  int64 LastNumSamples() const { return last_num_samples_; }
  /// Convenience: all frames of a signal in memory as a matrix.
  void Compute(const float *wave, int64 n, MatrixF *features);

 private:
  FrameFeatureComputer *computer_;
  FrameExtractionOptions opts_;
  FrameGeometry geometry_;
  std::vector<float> window_;
  int64 block_size_;
  int64 last_num_samples_ = 0;
  std::vector<float> buf_, feature_;
};

}  // namespace lipkit

#endif  // LIPKIT_FEAT_FEATURE_COMMON_H_
