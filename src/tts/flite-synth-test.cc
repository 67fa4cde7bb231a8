// tts/flite-synth-test.cc
#include "tts/flite-synth.h"

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

// One synthesizer for the whole program: flite is global state.
FliteSynthesizer &Synth() {
  static FliteSynthesizer synth;
  return synth;
}

TEST(FliteSynthesizer, PhonesStartInOrderInsideTheAudio) {
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  FliteSynthOptions opts;
  int32 rate = Synth().Synthesize("the cat sat on the mat", opts, &samples, &events);
  EXPECT_EQ(rate, 16000);
  // About a second and a half of speech.
  EXPECT_GT(samples.size(), 0.8 * 16000);
  EXPECT_LT(samples.size(), 3.0 * 16000);
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events.front().phoneme, "pau");
  EXPECT_EQ(events.front().start_sample, 0);
  EXPECT_EQ(events.back().phoneme, "pau");
  int32 non_pause = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(events[i].start_sample, events[i - 1].start_sample) << i;
    }
    EXPECT_LE(events[i].start_sample, static_cast<int32>(samples.size()));
    if (events[i].phoneme != "pau") ++non_pause;
  }
  // dh ax k ae t s ae t aa n dh ax m ae t: 15 phones.
  EXPECT_EQ(non_pause, 15);
}

TEST(FliteSynthesizer, SameTextGivesSameAudioWhateverCameBefore) {
  std::vector<int16> a, b, other;
  std::vector<PhonemeEvent> ea, eb, eo;
  FliteSynthOptions opts;
  Synth().Synthesize("seven eight nine", opts, &a, &ea);
  opts.voice = "awb";
  Synth().Synthesize("something else entirely", opts, &other, &eo);
  opts.voice = "slt";
  Synth().Synthesize("seven eight nine", opts, &b, &eb);
  EXPECT_EQ(a, b);
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) EXPECT_EQ(ea[i].start_sample, eb[i].start_sample);
}

TEST(FliteSynthesizer, StretchSlowsDownAndZeroRestoresTheVoice) {
  std::vector<int16> own, slow, again;
  std::vector<PhonemeEvent> e1, e2, e3;
  FliteSynthOptions opts;
  opts.voice = "kal16";
  Synth().Synthesize("seven eight nine", opts, &own, &e1);
  opts.duration_stretch = 1.5;
  Synth().Synthesize("seven eight nine", opts, &slow, &e2);
  EXPECT_GT(slow.size(), 1.3 * own.size());
  EXPECT_GT(e2.back().start_sample, 1.3 * e1.back().start_sample);
  opts.duration_stretch = 0;
  Synth().Synthesize("seven eight nine", opts, &again, &e3);
  EXPECT_EQ(own, again);
}

TEST(FliteSynthesizer, UnknownVoiceAndEmptyTextAreErrors) {
  std::vector<int16> samples;
  std::vector<PhonemeEvent> events;
  FliteSynthOptions opts;
  EXPECT_THROW(Synth().Synthesize(" \t", opts, &samples, &events), Error);
  opts.voice = "no-such-voice";
  EXPECT_THROW(Synth().Synthesize("hello", opts, &samples, &events), Error);
}

TEST(FliteSynthesizer, OnlyOneAtATime) {
  Synth();
  EXPECT_THROW(FliteSynthesizer second, Error);
}

TEST(FliteSynthOptions, ValidateRejectsOutOfRange) {
  FliteSynthOptions opts;
  EXPECT_NO_THROW(opts.Validate());
  opts.duration_stretch = 0.1f;
  EXPECT_THROW(opts.Validate(), Error);
  opts.duration_stretch = 1.2f;
  opts.f0_mean = 30;
  EXPECT_THROW(opts.Validate(), Error);
  opts.f0_mean = 120;
  EXPECT_NO_THROW(opts.Validate());
  EXPECT_EQ(opts.ToString(), "voice=slt duration-stretch=1.2 f0-mean=120");
}

}  // namespace
}  // namespace lipkit
