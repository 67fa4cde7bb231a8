// feat/wave-reader.h -- audio input through libsndfile: WAV (PCM 8/16/24/32
// bit, float), FLAC, and the other formats libsndfile reads, from files,
// "cmd |" pipes and offsets into wave archives; and Kaldi's wave archive
// entries (a RIFF file after the key) for reading and writing.
//
// Samples are scaled to the int16 range, as Kaldi sees 16-bit audio: a
// full-scale sample is +-32768 whatever the file's sample format, so
// features of 16-bit files equal Kaldi's.  (Kaldi itself reads 32-bit
// integer PCM unscaled; lipkit scales every format the same way.)
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_WAVE_READER_H_
#define LIPKIT_FEAT_WAVE_READER_H_

#include <cstdio>
#include <istream>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "base/types.h"
#include "feat/feature-common.h"
#include "matrix/matrix-common.h"

namespace lipkit {

/// Scale from libsndfile's normalised floats to Kaldi's int16 range.
constexpr float kWaveScale = 32768.0f;

/// An open audio stream, read in blocks of interleaved frames.
class WaveSource {
 public:
  WaveSource();
  ~WaveSource();
  WaveSource(const WaveSource &) = delete;
  WaveSource &operator=(const WaveSource &) = delete;

  /// Opens an rxfilename: a file, "cmd |" or "file:offset" (a RIFF entry
  /// inside a wave archive).  Throws lipkit::Error naming the file.
  void Open(const std::string &rxfilename);
  /// Opens audio held in memory (a wave archive entry); takes the bytes.
  void OpenMemory(std::string bytes, const std::string &name);

  float SampFreq() const { return samp_freq_; }
  int32 NumChannels() const { return num_channels_; }
  /// Samples per channel, or -1 when the stream is a pipe (its header's
  /// length cannot be trusted: writers to pipes cannot seek back to fix it).
  int64 NumSamples() const { return num_samples_; }
  /// Duration in seconds, when NumSamples() is known.
  double Duration() const { return num_samples_ / double(samp_freq_); }
  const std::string &Name() const { return name_; }

  /// Reads up to max frames of all channels, interleaved, in the int16
  /// range.  Returns frames read; 0 at the end.
  int64 ReadFrames(float *buf, int64 max);
  /// Reads everything that is left into a channels x samples matrix.
  void ReadAll(MatrixF *data);
  /// Closes; throws if a pipe command failed.
  void Close();

 private:
  void OpenCommon(const std::string &name);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  float samp_freq_ = 0.0f;
  int32 num_channels_ = 0;
  int64 num_samples_ = 0;
  int64 frames_read_ = 0;
  std::string name_;
};

/// One channel of a WaveSource as a SampleSource.
class ChannelSampleSource : public SampleSource {
 public:
  /// The source is not owned.
  ChannelSampleSource(WaveSource *wave, int32 channel);
  int64 NumSamples() const override { return wave_->NumSamples(); }
  int64 Read(float *buf, int64 max) override;

 private:
  WaveSource *wave_;
  int32 channel_;
  std::vector<float> interleaved_;
};

/// Reads one wave archive entry (a RIFF file whose length is in its
/// header) from a stream.  Throws on malformed input.
std::string ReadRiffBytes(std::istream &is, const std::string &where);

/// Writes audio as a 16-bit PCM RIFF/WAV file, as Kaldi writes wave archive
/// entries: data is channels x samples in the int16 range; values are
/// truncated toward zero and clipped (a warning counts clipped samples).
void WriteWave16(std::ostream &os, float samp_freq, const MatrixF &data);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_WAVE_READER_H_
