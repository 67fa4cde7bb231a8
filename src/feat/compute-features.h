// feat/compute-features.h -- the whole job of compute-lmfb and
// compute-mfcc: for each utterance of a wave table, pick the channel,
// check or convert the sample rate, stream the samples through a feature
// computer and write the rows as they come.
//
// Frame timing: feature frame t covers the samples
// [FrameStart(t), FrameStart(t) + frame length) and is stamped with the
// time FrameStart(t) / fs of its first sample (with --snip-edges=true; with
// --snip-edges=false its centre is at (t + 1/2) periods).  With
// --frame-rate=R, FrameStart(t) = round(t * fs / R), so audio frame t and
// video frame t (shown at t / R seconds) refer to the same instant at any
// length, where a whole-sample shift would drift.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_FEAT_COMPUTE_FEATURES_H_
#define LIPKIT_FEAT_COMPUTE_FEATURES_H_

#include <string>

#include "base/types.h"
#include "feat/feature-common.h"
#include "feat/feature-writer.h"
#include "feat/wave-reader.h"
#include "util/options-itf.h"

namespace lipkit {

/// Options of the feature programs beyond the features themselves
/// (Kaldi's compute-fbank-feats names and defaults, plus --resample).
struct FeatureTableOptions {
  int32 channel = -1;          ///< -1: the first (warns if there are more)
  bool resample = false;       ///< convert other sample rates with libsoxr
  bool allow_downsample = false;
  bool allow_upsample = false;
  float min_duration = 0.0f;   ///< seconds; shorter files give no output
  bool subtract_mean = false;
  std::string output_format = "kaldi";
  float vtln_warp = 1.0f;      ///< only 1.0 (VTLN is not supported)
  std::string utt2dur_wspecifier;

  void Register(OptionsItf *opts);
  void Validate() const;
};

/// Counts of one run.
struct FeatureTableStats {
  int64 num_done = 0, num_failed = 0, num_skipped = 0;
};

/// Computes the features of one opened utterance and writes them under
/// key.  Per-utterance problems (channel, sample rate, empty file, a pipe
/// that failed) throw lipkit::Error naming the key; the caller counts them.
/// Returns false if the utterance was skipped on purpose (--min-duration).
bool ComputeUtteranceFeatures(const std::string &key, WaveSource *wave,
                              const FeatureTableOptions &opts,
                              FrameFeatureComputer *computer,
                              FeatureWriter *writer, double *duration);

/// Runs ComputeUtteranceFeatures over a wave table.  A failed utterance is a
/// warning naming the key and is counted; the others are still processed.
/// Fatal problems (unreadable scp, a half-written archive entry) throw.
FeatureTableStats ComputeFeatureTable(FrameFeatureComputer *computer,
                                      const FeatureTableOptions &opts,
                                      const std::string &wav_rspecifier,
                                      const std::string &feats_wspecifier);

/// Logs the one summary line of a feature program and returns its exit
/// status: 0 if nothing failed and something was written, else 1.
int FeatureTableExitStatus(const FeatureTableStats &stats);

}  // namespace lipkit

#endif  // LIPKIT_FEAT_COMPUTE_FEATURES_H_
