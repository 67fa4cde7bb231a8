// avsynth/viseme-trajectory-test.cc
#include "avsynth/viseme-trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "base/log.h"

namespace lipkit {
namespace {

BscNames Names() { return BscNames::Read("conf/bsc_names_51.txt"); }
VisemeTable Table(const BscNames &n) {
  return VisemeTable::Read("conf/visemes.txt", n);
}

std::vector<PhoneSegment> Segs(
    const std::vector<std::tuple<std::string, double, double>> &v) {
  std::vector<PhoneSegment> out;
  for (const auto &x : v) {
    PhoneSegment s;
    s.phone = std::get<0>(x);
    s.start = std::get<1>(x);
    s.end = std::get<2>(x);
    out.push_back(s);
  }
  return out;
}

TEST(VisemeTrajectory, TableCoversEveryArpabetPhone) {
  BscNames n = Names();
  VisemeTable t = Table(n);
  const char *phones[] = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH",
                          "D",  "DH", "EH", "ER", "EY", "F",  "G",  "HH",
                          "IH", "IY", "JH", "K",  "L",  "M",  "N",  "NG",
                          "OW", "OY", "P",  "R",  "S",  "SH", "T",  "TH",
                          "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH", "SIL"};
  for (const char *p : phones) EXPECT_TRUE(t.Has(p)) << p;
  // Every speech column is one of the 32 speech shapes.
  BscNames speech = BscNames::Read("conf/bsc_names_speech32.txt");
  for (int32 c : t.SpeechColumns())
    EXPECT_GE(speech.Index(n.Name(c)), 0) << n.Name(c);
}

TEST(VisemeTrajectory, NormalizesPhoneLabels) {
  EXPECT_EQ(NormalizePhone("AH0"), "AH");
  EXPECT_EQ(NormalizePhone("t_B"), "T");
  EXPECT_EQ(NormalizePhone("sil"), "SIL");
  EXPECT_EQ(NormalizePhone("<unk>"), "SPN");
}

TEST(VisemeTrajectory, BilabialClosesLipsAndOpenVowelOpensJaw) {
  BscNames n = Names();
  VisemeTable t = Table(n);
  // "sil AA P AA sil": the lips close in the middle of P.
  auto segs = Segs({{"SIL", 0, 0.2}, {"AA", 0.2, 0.4}, {"P", 0.4, 0.48},
                    {"AA", 0.48, 0.7}, {"SIL", 0.7, 1.0}});
  CoarticulationOptions o;
  MatrixF x = SynthesizeSpeechBsc(segs, t, o, n.Dim(), 61, 60.0);
  int close = n.Index("mouthClose"), jaw = n.Index("jawOpen");
  int p_mid = static_cast<int>(0.44 * 60), aa_mid = static_cast<int>(0.3 * 60);
  EXPECT_GT(x(p_mid, close), 0.4f);
  EXPECT_LT(x(p_mid, jaw), 0.2f);
  EXPECT_GT(x(aa_mid, jaw), 0.5f);
  EXPECT_LT(x(aa_mid, close), 0.1f);
  EXPECT_LT(x(0, jaw), 0.05f);  // silence is neutral
  EXPECT_GE(x.minCoeff(), 0.0f);
  EXPECT_LE(x.maxCoeff(), 1.0f);
}

TEST(VisemeTrajectory, AnticipatesRoundingAndNeverJumps) {
  BscNames n = Names();
  VisemeTable t = Table(n);
  // "t uw": rounding starts before UW, during T (anticipatory coarticulation).
  auto segs = Segs({{"SIL", 0, 0.3}, {"T", 0.3, 0.38}, {"UW", 0.38, 0.6},
                    {"SIL", 0.6, 1.0}});
  CoarticulationOptions o;
  MatrixF x = SynthesizeSpeechBsc(segs, t, o, n.Dim(), 61, 60.0);
  int pucker = n.Index("mouthPucker");
  int t_mid = static_cast<int>(0.34 * 60);
  EXPECT_GT(x(t_mid, pucker), 0.2f) << "no anticipatory rounding";
  EXPECT_GT(x(static_cast<int>(0.5 * 60), pucker), 0.6f);
  // Continuity: a step function would jump by the whole target.
  for (int r = 1; r < x.rows(); r++)
    for (int c = 0; c < x.cols(); c++)
      EXPECT_LT(std::fabs(x(r, c) - x(r - 1, c)), 0.3f) << r << " " << c;
}

TEST(VisemeTrajectory, MotionIsSeededPerUtteranceAndBounded) {
  BscNames n = Names();
  MotionOptions m;
  m.blink_rate = 1.0;
  MatrixF a = MatrixF::Zero(600, n.Dim()), b = a, c = a, pa, pb, pc;
  AddSpeechIndependentMotion(m, n, 60.0, 7, "utt1", &a, &pa);
  AddSpeechIndependentMotion(m, n, 60.0, 7, "utt1", &b, &pb);
  AddSpeechIndependentMotion(m, n, 60.0, 7, "utt2", &c, &pc);
  EXPECT_EQ(a, b);
  EXPECT_EQ(pa, pb);
  EXPECT_NE(a, c);
  // About 10 blinks in 10 s at 1/s: count rising crossings of 0.5.
  int blink = n.Index("eyeBlinkLeft"), count = 0;
  for (int t = 1; t < a.rows(); t++)
    if (a(t - 1, blink) < 0.5f && a(t, blink) >= 0.5f) count++;
  EXPECT_GE(count, 3);
  EXPECT_LE(count, 20);
  EXPECT_GE(a.minCoeff(), 0.0f);
  EXPECT_LE(a.maxCoeff(), 1.0f);
  // Head motion within a few degrees and millimetres of the rest pose, the
  // head --head-distance-mm (600) in front of the camera.
  EXPECT_LT(pa.leftCols(3).cwiseAbs().maxCoeff(), 6.0 * M_PI / 180);
  EXPECT_LT(pa.middleCols(3, 2).cwiseAbs().maxCoeff(), 10.0);
  EXPECT_LT((pa.col(5).array() + 600.0f).abs().maxCoeff(), 10.0);
  EXPECT_GT(pa.leftCols(5).cwiseAbs().maxCoeff(), 0.0);
}

TEST(VisemeTrajectory, BadTableAndCtmAreErrors) {
  BscNames n = Names();
  EXPECT_THROW(VisemeTable::Parse("SIL jawOpen=0\nAA notAShape=0.5\n", "t", n),
               Error);
  EXPECT_THROW(VisemeTable::Parse("SIL jawOpen=0\nAA jawOpen=1.5\n", "t", n),
               Error);
  EXPECT_THROW(VisemeTable::Parse("AA jawOpen=0.5\n", "t", n), Error);  // no SIL
  VisemeTable t = Table(n);
  EXPECT_THROW(t.Lookup("QQ"), Error);
}

}  // namespace
}  // namespace lipkit
