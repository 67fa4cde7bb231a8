// feat/wave-reader-test.cc -- audio input (formats, channels, archives),
// resampling and the streaming feature writer.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/wave-reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/log.h"
#include "base/read-limits.h"
#include "feat/feature-writer.h"
#include "feat/resample.h"
#include "feat/wave-table.h"
#include "matrix/table-types.h"
#include "util/kaldi-io.h"

namespace lipkit {
namespace {

MatrixF ReadWave(const std::string &name) {
  WaveSource w;
  w.Open(name);
  MatrixF m;
  w.ReadAll(&m);
  w.Close();
  return m;
}

TEST(WaveSource, SixteenBitSamplesAreInt16Values) {
  WaveSource w;
  w.Open("tests/data/wav/espeak_01.wav");
  EXPECT_EQ(w.SampFreq(), 16000.0f);
  EXPECT_EQ(w.NumChannels(), 1);
  EXPECT_EQ(w.NumSamples(), 59025);
  MatrixF m;
  w.ReadAll(&m);
  ASSERT_EQ(m.cols(), 59025);
  float peak = 0;
  for (int64 i = 0; i < m.cols(); i++) {
    ASSERT_EQ(m(0, i), std::round(m(0, i)));  // whole numbers
    peak = std::max(peak, std::abs(m(0, i)));
  }
  EXPECT_GT(peak, 1000.0f);
  EXPECT_LE(peak, 32768.0f);
}

TEST(WaveSource, OtherFormatsScaleToTheSameSamples) {
  const MatrixF ref = ReadWave("tests/data/wav/espeak_01.wav");
  for (const char *f : {"tests/data/feat/espeak_01.flac",
                        "tests/data/feat/espeak_01_s24.wav",
                        "tests/data/feat/espeak_01_f32.wav"}) {
    const MatrixF m = ReadWave(f);
    ASSERT_EQ(m.cols(), ref.cols()) << f;
    EXPECT_EQ((m - ref).cwiseAbs().maxCoeff(), 0.0f) << f;
  }
  const MatrixF st = ReadWave("tests/data/feat/stereo_01_01padded.wav");
  ASSERT_EQ(st.rows(), 2);
  EXPECT_EQ((st.row(0).head(ref.cols()) - ref.row(0)).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ((st.row(1) - ReadWave("tests/data/wav/espeak_01_padded.wav").row(0))
                .cwiseAbs().maxCoeff(), 0.0f);
}

TEST(WaveSource, EmptyPipeAndErrors) {
  WaveSource e;
  e.Open("tests/data/wav/empty_0.wav");
  EXPECT_EQ(e.NumSamples(), 0);
  WaveSource p;
  p.Open("sox tests/data/wav/short_0.1s.wav -t wav - |");
  EXPECT_EQ(p.NumSamples(), -1);  // pipes: read to the end
  MatrixF m;
  p.ReadAll(&m);
  EXPECT_EQ(m.cols(), 1600);
  p.Close();
  WaveSource missing;
  EXPECT_THROW(missing.Open("tests/data/wav/no_such.wav"), Error);
  WaveSource text;
  EXPECT_THROW(text.Open("tests/data/feat/spk2utt"), Error);
}

// A WAV file in memory: `claim` samples in the header, `samples` after it
// (16-bit PCM, or 32-bit float).
std::string WavBytes(uint32 claim, const std::vector<float> &samples,
                     bool float_fmt) {
  auto le = [](std::string *s, uint32 v, int n) {
    for (int i = 0; i < n; i++) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  const int bps = float_fmt ? 4 : 2;
  std::string b = "RIFF";
  le(&b, 36 + claim * bps, 4);
  b += "WAVEfmt ";
  le(&b, 16, 4);
  le(&b, float_fmt ? 3 : 1, 2);
  le(&b, 1, 2);
  le(&b, 16000, 4);
  le(&b, 16000 * bps, 4);
  le(&b, bps, 2);
  le(&b, bps * 8, 2);
  b += "data";
  le(&b, claim * bps, 4);
  for (float x : samples) {
    if (float_fmt) {
      b.append(reinterpret_cast<const char *>(&x), 4);
    } else {
      le(&b, static_cast<uint32>(static_cast<int32>(x)) & 0xffff, 2);
    }
  }
  return b;
}

std::string WriteTemp(const std::string &name, const std::string &bytes) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(WaveSource, NonFiniteFloatSamplesAreAnErrorNamingTheFile) {
  std::vector<float> x(1000, 0.25f);
  x[300] = std::nanf("");
  const std::string nan_path = WriteTemp("lk-nan.wav", WavBytes(1000, x, true));
  x[300] = 3e38f;
  const std::string big_path = WriteTemp("lk-big.wav", WavBytes(1000, x, true));
  for (const std::string &path : {nan_path, big_path}) {
    try {
      ReadWave(path);
      ADD_FAILURE() << path << ": no error";
    } catch (const Error &e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("Audio " + path + ": sample 300 (channel 0) is "),
                std::string::npos)
          << m;
    }
  }
}

TEST(WaveSource, HeaderPromisingMoreThanTheFileHoldsWarns) {
  std::vector<float> x(1000, 100.0f);
  const std::string path = WriteTemp("lk-trunc.wav", WavBytes(4000, x, false));
  ::testing::internal::CaptureStderr();
  MatrixF m = ReadWave(path);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(m.cols(), 1000);
  EXPECT_NE(err.find("Audio " + path + ": its header promises 8000 bytes of "
                     "sample data but the file holds 2000"),
            std::string::npos)
      << err;
}

TEST(WaveSource, LongerThanTheReadLimitIsRefused) {
  std::vector<float> x(1000, 100.0f);
  const std::string path = WriteTemp("lk-long.wav", WavBytes(1000, x, false));
  SetMaxReadElements(999);
  try {
    ReadWave(path);
    ADD_FAILURE() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("impossible dimensions 1000 x 1 ("),
              std::string::npos)
        << e.what();
  }
  SetMaxReadElements(0);
  EXPECT_EQ(ReadWave(path).cols(), 1000);
}

TEST(WriteWave16, RoundTripThroughAnArchiveEntry) {
  MatrixF data(2, 5);
  data << 0, 1, -1, 32767, -32768, 100.7f, -100.7f, 5, 6, 7;
  std::ostringstream os;
  WriteWave16(os, 8000, data);
  std::istringstream is(os.str() + "trailing");
  std::string bytes = ReadRiffBytes(is, "test");
  EXPECT_EQ(bytes.size(), 44u + 2 * 5 * 2);
  WaveSource w;
  w.OpenMemory(bytes, "test");
  EXPECT_EQ(w.SampFreq(), 8000.0f);
  MatrixF back;
  w.ReadAll(&back);
  ASSERT_EQ(back.rows(), 2);
  EXPECT_EQ(back(0, 3), 32767.0f);
  EXPECT_EQ(back(0, 4), -32768.0f);
  EXPECT_EQ(back(1, 0), 100.0f);   // truncated toward zero, as Kaldi
  EXPECT_EQ(back(1, 1), -100.0f);
  std::istringstream bad("RIFX....");
  EXPECT_THROW(ReadRiffBytes(bad, "bad"), Error);
}

TEST(Resample, SineKeepsFrequencyAmplitudeAndLength) {
  const int64 n = 44100;
  std::vector<float> x(n);
  for (int64 i = 0; i < n; i++) x[i] = 10000.0f * std::sin(2 * M_PI * 1000.0 * i / 44100.0);
  std::vector<float> y = Resample(x.data(), n, 44100, 16000);
  ASSERT_EQ(static_cast<int64>(y.size()), ResampledLength(n, 44100, 16000));
  ASSERT_EQ(y.size(), 16000u);
  // Away from the edges the output is the same sine at 16 kHz.
  double err = 0;
  for (int64 i = 1000; i < 15000; i++)
    err = std::max(err, std::abs(y[i] - 10000.0 * std::sin(2 * M_PI * 1000.0 * i / 16000.0)));
  EXPECT_LT(err, 10.0);  // 60 dB below the signal
  EXPECT_EQ(ResampledLength(123457, 48000, 16000), 41152);
  EXPECT_EQ(ResampledLength(100, 8000, 16000), 200);
}

TEST(FeatureWriter, StreamedArchiveEqualsTableWriter) {
  MatrixF a = MatrixF::Random(7, 3), b(0, 0);
  const std::string dir = ::testing::TempDir();
  {
    FeatureWriter w("ark,scp:" + dir + "s.ark," + dir + "s.scp");
    w.Begin("utt1", 7, 3);
    for (int r = 0; r < 7; r++) w.AddRow(a.row(r).data());
    w.End();
    w.Write("utt2", b);
    w.Begin("utt3", -1, 3);  // length unknown: collected
    for (int r = 0; r < 7; r++) w.AddRow(a.row(r).data());
    w.End();
    EXPECT_TRUE(w.Close());
  }
  {
    BaseFloatMatrixWriter w("ark:" + dir + "t.ark");
    w.Write("utt1", a);
    w.Write("utt2", b);
    w.Write("utt3", a);
    EXPECT_TRUE(w.Close());
  }
  EXPECT_EQ(ReadWholeFile(dir + "s.ark"), ReadWholeFile(dir + "t.ark"));
  RandomAccessBaseFloatMatrixReader r("scp:" + dir + "s.scp");
  EXPECT_EQ(r.Value("utt3"), a);
  EXPECT_EQ(r.Value("utt2").rows(), 0);
  FeatureWriter w("ark:" + dir + "u.ark");
  w.Begin("k", 2, 3);
  w.AddRow(a.row(0).data());
  EXPECT_THROW(w.End(), Error);  // fewer rows than promised
  EXPECT_THROW(FeatureWriter("bogus"), Error);
}

TEST(SequentialWaveReader, ScriptAndArchive) {
  const std::string dir = ::testing::TempDir();
  {
    WaveArchiveWriter w("ark:" + dir + "w.ark");
    MatrixF m = ReadWave("tests/data/wav/short_0.1s.wav");
    w.Write("a", 16000, m);
    w.Write("b", 16000, m.leftCols(800));
    EXPECT_TRUE(w.Close());
  }
  SequentialWaveReader r("ark:" + dir + "w.ark");
  std::vector<int64> lengths;
  for (; !r.Done(); r.Next()) {
    WaveSource s;
    r.OpenValue(&s);
    lengths.push_back(s.NumSamples());
  }
  EXPECT_EQ(lengths, (std::vector<int64>{1600, 800}));
  EXPECT_THROW(SequentialWaveReader("scp:tests/data/no_such.scp"), Error);
}

}  // namespace
}  // namespace lipkit
