// feat/compute-features.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/compute-features.h"

#include <memory>

#include "base/log.h"
#include "base/timer.h"
#include "feat/resample.h"
#include "feat/wave-table.h"
#include "util/table-types.h"

namespace lipkit {

void FeatureTableOptions::Register(OptionsItf *opts) {
  opts->Register("channel", &channel,
                 "Channel to extract (-1 -> expect mono, 0 -> left, 1 -> "
                 "right)");
  opts->Register("resample", &resample,
                 "If true, audio at another sample rate than "
                 "--sample-frequency is converted (libsoxr, high quality); "
                 "if false such audio is an error of that utterance");
  opts->Register("allow-downsample", &allow_downsample,
                 "If true, allow the input to have a higher sample rate "
                 "(it is converted, as with --resample)");
  opts->Register("allow-upsample", &allow_upsample,
                 "If true, allow the input to have a lower sample rate (it "
                 "is converted, as with --resample)");
  opts->Register("min-duration", &min_duration,
                 "Minimum duration of segments to process (in seconds).");
  opts->Register("subtract-mean", &subtract_mean,
                 "Subtract mean of each feature file [CMS]; not recommended "
                 "to do it this way.");
  opts->Register("output-format", &output_format,
                 "Format of the output files [kaldi] (htk is not supported)");
  opts->Register("vtln-warp", &vtln_warp,
                 "Vtln warp factor (only 1.0: VTLN is not supported)");
  opts->Register("write-utt2dur", &utt2dur_wspecifier,
                 "Wspecifier to write duration of each utterance in seconds, "
                 "e.g. 'ark,t:utt2dur'.");
}

void FeatureTableOptions::Validate() const {
  if (output_format != "kaldi")
    LK_ERR << "--output-format=" << output_format
           << " is not supported (only kaldi)";
  if (vtln_warp != 1.0f)
    LK_ERR << "--vtln-warp=" << vtln_warp
           << ": VTLN warping is not supported (only 1.0)";
  if (channel < -1) LK_ERR << "--channel must be >= -1, got " << channel;
}

bool ComputeUtteranceFeatures(const std::string &key, WaveSource *wave,
                              const FeatureTableOptions &opts,
                              FrameFeatureComputer *computer,
                              FeatureWriter *writer, double *duration) {
  const FrameExtractionOptions &fopts = computer->GetFrameOptions();
  const int32 num_chan = wave->NumChannels();
  int32 chan = opts.channel;
  if (chan == -1) {
    chan = 0;
    if (num_chan != 1)
      LK_WARN << "Channel not specified but " << key << " has " << num_chan
              << " channels; using channel 0";
  } else if (chan >= num_chan) {
    LK_ERR << "Utterance " << key << " (" << wave->Name() << ") has "
           << num_chan << " channels but --channel=" << opts.channel;
  }
  const float fs = wave->SampFreq();
  *duration = wave->NumSamples() >= 0 ? wave->Duration() : -1.0;
  if (wave->NumSamples() == 0)
    LK_ERR << "Utterance " << key << " (" << wave->Name()
           << ") is empty: 0 samples";
  if (*duration >= 0 && *duration < opts.min_duration) {
    LK_WARN << "Utterance " << key << " is too short (" << *duration
            << " sec): producing no output.";
    return false;
  }
  ChannelSampleSource channel_source(wave, chan);
  SampleSource *source = &channel_source;
  std::unique_ptr<ResamplingSource> resampler;
  if (fs != fopts.samp_freq) {
    const bool allowed = opts.resample ||
                         (fs > fopts.samp_freq && opts.allow_downsample) ||
                         (fs < fopts.samp_freq && opts.allow_upsample);
    if (!allowed)
      LK_ERR << "Sample frequency mismatch for " << key << " ("
             << wave->Name() << "): the file is at " << fs
             << " Hz but --sample-frequency=" << fopts.samp_freq
             << " (use --resample=true to convert it)";
    resampler.reset(new ResamplingSource(&channel_source, fs, fopts.samp_freq));
    source = resampler.get();
  }
  StreamingFeatureExtractor extractor(computer);
  const int32 dim = computer->Dim();
  int64 frames_seen = -1;
  // A pipe's length is known only once it is read (before the first frame
  // is computed): an empty one is the same error as an empty file.
  auto check_not_empty = [&]() {
    if (extractor.LastNumSamples() == 0)
      LK_ERR << "Utterance " << key << " (" << wave->Name()
             << ") is empty: 0 samples";
  };
  if (opts.subtract_mean) {
    MatrixF feats;
    int64 r = 0;
    extractor.Run(
        source,
        [&](int64 n) {
          check_not_empty();
          feats.resize(n, dim);
        },
        [&](const float *row) {
          std::copy(row, row + dim, feats.row(r++).data());
        });
    if (feats.rows() > 0) {
      const Eigen::RowVectorXd mean =
          feats.cast<double>().colwise().sum() / double(feats.rows());
      feats.rowwise() -= mean.cast<float>();
    }
    writer->Write(key, feats);
  } else {
    extractor.Run(
        source,
        [&](int64 n) {
          check_not_empty();
          frames_seen = n;
          writer->Begin(key, n, dim);
        },
        [&](const float *row) { writer->AddRow(row); });
    writer->End();
  }
  if (frames_seen == 0)
    LK_WARN << "Utterance " << key << " is shorter than one frame: wrote an "
            << "empty matrix";
  wave->Close();
  // Pipes: the length is known once read (in samples at the output rate).
  if (*duration < 0) *duration = extractor.LastNumSamples() / double(fopts.samp_freq);
  return true;
}

FeatureTableStats ComputeFeatureTable(FrameFeatureComputer *computer,
                                      const FeatureTableOptions &opts,
                                      const std::string &wav_rspecifier,
                                      const std::string &feats_wspecifier) {
  opts.Validate();
  SequentialWaveReader reader(wav_rspecifier);
  FeatureWriter writer(feats_wspecifier);
  BaseFloatWriter utt2dur;
  if (!opts.utt2dur_wspecifier.empty() && !utt2dur.Open(opts.utt2dur_wspecifier))
    LK_ERR << "Cannot open " << opts.utt2dur_wspecifier;
  FeatureTableStats stats;
  for (; !reader.Done(); reader.Next()) {
    const std::string key = reader.Key();
    try {
      WaveSource wave;
      reader.OpenValue(&wave);
      double duration = 0.0;
      if (!ComputeUtteranceFeatures(key, &wave, opts, computer, &writer,
                                    &duration)) {
        stats.num_skipped++;
        continue;
      }
      if (utt2dur.IsOpen()) utt2dur.Write(key, static_cast<float>(duration));
      stats.num_done++;
      LK_VLOG(2) << "Processed features for key " << key;
    } catch (const Error &e) {
      // Rows already in the archive cannot be taken back.
      if (writer.InMatrix())
        LK_ERR << "Failed in the middle of utterance " << key
               << " after writing part of it: " << e.message();
      LK_WARN << "Failed to compute features for utterance " << key << ": "
              << e.message();
      stats.num_failed++;
    }
  }
  bool ok = reader.Close();
  ok = writer.Close() && ok;
  if (utt2dur.IsOpen()) ok = utt2dur.Close() && ok;
  if (!ok) LK_ERR << "Error closing the input or output tables";
  return stats;
}

int FeatureTableExitStatus(const FeatureTableStats &stats) {
  LK_LOG << "Done " << stats.num_done << " out of "
         << stats.num_done + stats.num_failed + stats.num_skipped
         << " utterances (" << stats.num_failed << " failed, "
         << stats.num_skipped << " too short).";
  return (stats.num_failed == 0 && stats.num_done > 0) ? 0 : 1;
}

}  // namespace lipkit
