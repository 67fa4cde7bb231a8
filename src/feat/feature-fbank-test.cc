// feat/feature-fbank-test.cc -- filterbank features against Kaldi's own
// archives (tests/data/kaldi), within 1e-4 absolute.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/feature-fbank.h"

#include <gtest/gtest.h>

#include <cmath>

#include "feat/feature-mfcc.h"
#include "feat/wave-reader.h"
#include "matrix/table-types.h"

namespace lipkit {
namespace {

const char *kData = "tests/data";

// Computes features of every utterance of a wav.scp and compares them with
// a Kaldi archive; returns the largest absolute difference.
double CompareWithKaldi(FrameFeatureComputer *computer, const std::string &scp,
                        const std::string &ark, int32 *num_utts) {
  std::vector<ScriptEntry> entries;
  ReadScriptFile(std::string(kData) + "/" + scp, &entries);
  RandomAccessBaseFloatMatrixReader ref("ark:" + std::string(kData) + "/" + ark);
  StreamingFeatureExtractor extractor(computer);
  double worst = 0.0;
  *num_utts = 0;
  for (const ScriptEntry &e : entries) {
    WaveSource wave;
    wave.Open(std::string(kData) + "/" + e.rxfilename);
    ChannelSampleSource src(&wave, 0);
    MatrixF feats;
    int64 r = 0;
    extractor.Run(
        &src, [&](int64 n) { feats.resize(n, computer->Dim()); },
        [&](const float *row) {
          std::copy(row, row + computer->Dim(), feats.row(r++).data());
        });
    EXPECT_TRUE(ref.HasKey(e.key)) << e.key;
    const MatrixF &want = ref.Value(e.key);
    EXPECT_EQ(want.rows(), feats.rows()) << e.key;
    EXPECT_EQ(want.cols(), feats.cols()) << e.key;
    if (want.rows() != feats.rows() || want.cols() != feats.cols()) continue;
    double d = (want - feats).cwiseAbs().maxCoeff();
    EXPECT_LE(d, 1e-4) << e.key;
    worst = std::max(worst, d);
    ++*num_utts;
  }
  return worst;
}

TEST(FbankComputer, MatchesKaldiHamming40) {
  FbankOptions opts;
  opts.mel_opts.num_bins = 40;
  opts.frame_opts.window_type = "hamming";
  opts.frame_opts.dither = 0.0f;
  FbankComputer fbank(opts);
  int32 n;
  double d = CompareWithKaldi(&fbank, "wav/wav.scp", "kaldi/fbank40_hamming_10ms.ark", &n);
  EXPECT_EQ(n, 10);
  RecordProperty("max_abs_diff", std::to_string(d));
}

TEST(FbankComputer, MatchesKaldiDefaults) {
  FbankOptions opts;
  opts.frame_opts.dither = 0.0f;
  FbankComputer fbank(opts);
  int32 n;
  double d = CompareWithKaldi(&fbank, "wav/wav.scp", "kaldi/fbank_default_dither0.ark", &n);
  EXPECT_EQ(n, 10);
  RecordProperty("max_abs_diff", std::to_string(d));
}

TEST(FbankComputer, MatchesKaldi44k) {
  FbankOptions opts;
  opts.mel_opts.num_bins = 40;
  opts.frame_opts.window_type = "hamming";
  opts.frame_opts.dither = 0.0f;
  opts.frame_opts.samp_freq = 44100.0f;
  FbankComputer fbank(opts);
  int32 n;
  double d = CompareWithKaldi(&fbank, "wav/wav_44k.scp", "kaldi/fbank40_hamming_10ms_44k.ark", &n);
  EXPECT_EQ(n, 1);
  RecordProperty("max_abs_diff", std::to_string(d));
}

TEST(MfccComputer, MatchesKaldiDefaults) {
  MfccOptions opts;
  opts.frame_opts.dither = 0.0f;
  MfccComputer mfcc(opts);
  int32 n;
  double d = CompareWithKaldi(&mfcc, "wav/wav.scp", "kaldi/mfcc13.ark", &n);
  EXPECT_EQ(n, 10);
  RecordProperty("max_abs_diff", std::to_string(d));
}

}  // namespace
}  // namespace lipkit
