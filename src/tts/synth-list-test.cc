// tts/synth-list-test.cc
#include "tts/synth-list.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "base/log.h"
#include "feat/wave-reader.h"
#include "util/kaldi-io.h"

namespace lipkit {
namespace {

std::string TempDir() {
  char tmpl[] = "/tmp/synth-list-test.XXXXXX";
  const char *d = mkdtemp(tmpl);
  if (d == nullptr) LK_ERR << "mkdtemp failed";
  return d;
}

TEST(ParseSynthLine, FieldsWithAndWithoutVoice) {
  SynthLine l;
  ASSERT_TRUE(ParseSynthLine("u1 150 40  hello   world \r", false, &l));
  EXPECT_EQ(l.utt, "u1");
  EXPECT_EQ(l.voice, "-");
  EXPECT_EQ(l.rate, "150");
  EXPECT_EQ(l.pitch, "40");
  EXPECT_EQ(l.text, "hello   world");
  ASSERT_TRUE(ParseSynthLine("u2 en+f2 - - hi", true, &l));
  EXPECT_EQ(l.voice, "en+f2");
  EXPECT_EQ(l.rate, "-");
  EXPECT_EQ(l.text, "hi");
  EXPECT_FALSE(ParseSynthLine("u3 - -", false, &l));
  EXPECT_FALSE(ParseSynthLine("u3 - -    ", false, &l));
  EXPECT_FALSE(ParseSynthLine("u4 v - -", true, &l));
  EXPECT_FALSE(ParseSynthLine("", false, &l));
}

TEST(SynthLineValues, NumbersOrErrorsNamingTheField) {
  EXPECT_EQ(SynthLineInt("150", "rate"), 150);
  EXPECT_FLOAT_EQ(SynthLineFloat("1.25", "stretch"), 1.25f);
  try {
    SynthLineInt("1.5", "rate");
    FAIL() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("the rate '1.5' is not an integer"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SynthLineFloat("fast", "stretch"), Error);
}

TEST(WriteSynthWaves, EachRateGetsItsFileAndTheResampledLength) {
  const std::string dir = TempDir();
  ASSERT_EQ(system(("mkdir " + dir + "/b").c_str()), 0);
  // 0.5 s of a 440 Hz tone at 22050 Hz.
  std::vector<int16> x(11025);
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<int16>(std::lround(8000 * std::sin(2 * M_PI * 440 * i / 22050.0)));
  WriteSynthWaves("tone", x, 22050, {{16000, dir}, {22050, dir + "/b"}});
  WaveSource a;
  a.Open(dir + "/tone.wav");
  EXPECT_EQ(a.SampFreq(), 16000);
  EXPECT_EQ(a.NumSamples(), 8000);  // round(11025 * 16000 / 22050)
  MatrixF ya;
  a.ReadAll(&ya);
  // The tone keeps its level through the resampler (RMS 8000 / sqrt 2, within 2%).
  double ss = 0;
  for (int64 i = 1000; i < 7000; ++i) ss += double(ya(0, i)) * ya(0, i);
  EXPECT_NEAR(std::sqrt(ss / 6000), 8000 / std::sqrt(2.0), 0.02 * 8000 / std::sqrt(2.0));
  WaveSource b;
  b.Open(dir + "/b/tone.wav");
  EXPECT_EQ(b.SampFreq(), 22050);
  MatrixF yb;
  b.ReadAll(&yb);
  ASSERT_EQ(yb.cols(), static_cast<int64>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) ASSERT_EQ(yb(0, i), x[i]) << i;  // same rate: the samples as they are
  EXPECT_THROW(WriteSynthWaves("tone", x, 22050, {{16000, dir + "/none"}}), Error);
  ASSERT_EQ(system(("rm -rf " + dir).c_str()), 0);
}

TEST(SynthesizeList, TimingLinesWavsAndCountedFailures) {
  const std::string dir = TempDir();
  const std::string list = dir + "/list";
  {
    std::ofstream os(list);
    os << "a 2 - one two\n"
       << "broken line\n"
       << "b 3 x three\n"   // the fake engine rejects pitch x
       << "c 1 - four\n";
  }
  // A fake engine: `rate` samples of silence per word at 8 kHz, a phone per word.
  SynthFunction fake = [](const SynthLine &l, std::vector<int16> *samples, std::vector<PhonemeEvent> *events) {
    if (l.pitch == "x") LK_ERR << "bad pitch";
    int32 per = SynthLineInt(l.rate, "rate") * 100;
    std::istringstream words(l.text);
    std::string w;
    samples->clear();
    events->clear();
    while (words >> w) {
      events->push_back({w, static_cast<int32>(samples->size())});
      samples->resize(samples->size() + per);
    }
    return 8000;
  };
  std::ostringstream timings;
  SynthListStats st = SynthesizeList(list, false, fake, {{8000, dir}}, &timings);
  EXPECT_EQ(st.num_done, 2);
  EXPECT_EQ(st.num_fail, 2);
  EXPECT_DOUBLE_EQ(st.seconds, (400 + 100) / 8000.0);
  EXPECT_EQ(timings.str(), "a 400 8000 one 0 two 200\nc 100 8000 four 0\n");
  WaveSource w;
  w.Open(dir + "/a.wav");
  EXPECT_EQ(w.NumSamples(), 400);
  EXPECT_NE(access((dir + "/b.wav").c_str(), F_OK), 0);
  ASSERT_EQ(system(("rm -rf " + dir).c_str()), 0);
}

TEST(SynthesizeList, FreshPerVoiceGivesEachVoiceTheStartingState) {
  const std::string dir = TempDir();
  const std::string list = dir + "/list";
  {
    std::ofstream os(list);
    os << "a v1 1 - x\n" << "b v1 1 - x\n" << "c v2 1 - x\n" << "d v1 1 - x\n" << "bad\n";
  }
  // A fake engine with memory: each utterance is one sample longer than the
  // one before it in this process.
  int32 spoken = 0;
  SynthFunction fake = [&spoken](const SynthLine &, std::vector<int16> *samples,
                                 std::vector<PhonemeEvent> *events) {
    ++spoken;
    samples->assign(spoken, 0);
    events->assign(1, PhonemeEvent{"p", 0});
    return 8000;
  };
  std::ostringstream shared;
  SynthListStats st = SynthesizeList(list, true, fake, {{8000, dir}}, &shared);
  EXPECT_EQ(shared.str(), "a 1 8000 p 0\nb 2 8000 p 0\nc 3 8000 p 0\nd 4 8000 p 0\n");
  EXPECT_EQ(st.num_fail, 1);
  // In children: runs of one voice (a b | c | d) each start from this
  // process's state, and the parent's state is left as it was. The children
  // write to a file descriptor, as a program's stdout is one.
  spoken = 0;
  const std::string out = dir + "/timings";
  {
    std::ofstream fresh(out);
    st = SynthesizeList(list, true, fake, {{8000, dir}}, &fresh, true);
  }
  EXPECT_EQ(spoken, 0);
  EXPECT_EQ(st.num_done, 4);
  EXPECT_EQ(st.num_fail, 1);
  EXPECT_DOUBLE_EQ(st.seconds, 5 / 8000.0);
  std::ifstream in(out);
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_EQ(got.str(), "a 1 8000 p 0\nb 2 8000 p 0\nc 1 8000 p 0\nd 1 8000 p 0\n");
  ASSERT_EQ(system(("rm -rf " + dir).c_str()), 0);
}

TEST(SynthListOptions, OutputsAndSummary) {
  SynthListOptions o;
  std::vector<WaveOutput> one = o.Outputs("/a", "");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].sample_rate, 16000);
  std::vector<WaveOutput> two = o.Outputs("/a", "/b");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[1].sample_rate, 48000);
  EXPECT_EQ(two[1].dir, "/b");
  SynthListStats st;
  st.num_done = 3;
  st.num_fail = 1;
  st.seconds = 2.5;
  EXPECT_EQ(SynthListOptions::Summary(st, "voice=x", two),
            "synthesized 3 utterances (2.5 s of audio), 1 failed; voice=x, "
            "WAV at 16000 Hz and 48000 Hz");
  o.sample_rate_2 = 4000;  // below 8 kHz
  EXPECT_THROW(o.Outputs("/a", "/b"), std::exception);
}

}  // namespace
}  // namespace lipkit
