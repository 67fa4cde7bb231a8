// bsc/bsc-retarget-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-retarget.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "base/log.h"

namespace lipkit {
namespace {

std::string ErrorOf(const std::string &text, const BscNames &names) {
  try {
    RetargetMap::Parse(text, "map.txt").Matrix(names);
  } catch (const Error &e) {
    return e.what();
  }
  return "no error";
}

BscNames Names3() {
  return BscNames({"jawOpen", "mouthClose", "mouthPucker"}, "names3.txt");
}

TEST(RetargetMap, BuildsTheMatrixInFileOrder) {
  RetargetMap m = RetargetMap::Parse(
      "# rig\nLipsClosed mouthClose=1 jawOpen=-0.5\n\nmouthPucker  # copy\n"
      "JawOpen jawOpen=2\n",
      "map.txt");
  ASSERT_EQ(m.NumTargets(), 3);
  EXPECT_EQ(m.TargetNames().Name(0), "LipsClosed");
  EXPECT_EQ(m.TargetNames().Name(1), "mouthPucker");
  EXPECT_EQ(m.NumIdentity(), 1);
  MatrixD w = m.Matrix(Names3());
  MatrixD want(3, 3);
  want << -0.5, 1, 0, 0, 0, 1, 2, 0, 0;
  EXPECT_EQ(w, want);
}

TEST(RetargetMap, ShippedJawLipsMapReadsTheSpeechShapes) {
  // Runs from the repository root (tests/run_unit.sh does).
  RetargetMap m = RetargetMap::Read("conf/retarget_jaw_lips.txt");
  EXPECT_EQ(m.TargetNames().Names(),
            (std::vector<std::string>{"JawOpen", "LipsClosed", "LipsWide",
                                      "LipsPucker", "LipsFunnel", "LipUpperUp",
                                      "LipLowerDown"}));
  BscNames speech = BscNames::Read("conf/bsc_names_speech32.txt");
  BscNames all = BscNames::Read("conf/bsc_names_51.txt");
  MatrixD w32 = m.Matrix(speech), w51 = m.Matrix(all);
  EXPECT_EQ(w32(0, speech.Index("jawOpen")), 1.0);
  EXPECT_EQ(w32(2, speech.Index("mouthPucker")), -0.5);
  // The same map on either names file: the same weights per shape name.
  for (int32 j = 0; j < speech.Dim(); ++j)
    EXPECT_EQ(w32.col(j), w51.col(all.Index(speech.Name(j)))) << speech.Name(j);
  // The 51 shapes that are not speech shapes get no weight.
  EXPECT_DOUBLE_EQ(w51.cwiseAbs().sum(), w32.cwiseAbs().sum());
}

TEST(RetargetMap, ErrorsNameTheLineAndTheName) {
  BscNames n = Names3();
  std::string m = ErrorOf("A jawOpen=1\nB mouthClos=1\n", n);
  EXPECT_NE(m.find("map.txt:2: target 'B': unknown source 'mouthClos'"), std::string::npos) << m;
  EXPECT_NE(m.find("not among the 3 names of names3.txt"), std::string::npos) << m;
  m = ErrorOf("A MouthClose=1\n", n);
  EXPECT_NE(m.find("did you mean 'mouthClose'"), std::string::npos) << m;
  m = ErrorOf("A jawOpen=1\nJawOpen\n", n);
  EXPECT_NE(m.find("map.txt:2: target 'JawOpen' has no sources and is not a source name "
                   "(did you mean 'jawOpen'?)"),
            std::string::npos) << m;
  m = ErrorOf("A jawOpen=x\n", n);
  EXPECT_NE(m.find("map.txt:1: weight of source 'jawOpen' is not a finite number: 'x'"),
            std::string::npos) << m;
  m = ErrorOf("A jawOpen=inf\n", n);
  EXPECT_NE(m.find("not a finite number"), std::string::npos) << m;
  m = ErrorOf("A jawOpen=1\nA mouthClose=1\n", n);
  EXPECT_NE(m.find("map.txt:2: target 'A' is already on line 1"), std::string::npos) << m;
  m = ErrorOf("A jawOpen=1 jawOpen=2\n", n);
  EXPECT_NE(m.find("source 'jawOpen' given twice for target 'A'"), std::string::npos) << m;
  m = ErrorOf("A jawOpen:1\n", n);
  EXPECT_NE(m.find("expected <source>=<weight>, got 'jawOpen:1'"), std::string::npos) << m;
  m = ErrorOf("\n# only comments\n", n);
  EXPECT_NE(m.find("map.txt: no target lines"), std::string::npos) << m;
  m = ErrorOf("A jawOpen=1\na mouthClose=1\n", n);
  EXPECT_NE(m.find("differ only in case"), std::string::npos) << m;
  EXPECT_THROW(RetargetMap::Read("/nonexistent/map.txt"), Error);
}

TEST(Retarget, SumsAndClamps) {
  RetargetMap m = RetargetMap::Parse(
      "Closed mouthClose=1 jawOpen=-0.5\nmouthPucker\nJaw jawOpen=2\n", "m");
  BscNames n = Names3();
  MatrixD w = m.Matrix(n);
  MatrixF in(2, 3), out;
  in << 0.25f, 0.5f, 0.75f,   // Closed 0.375, pucker 0.75, Jaw 0.5
      0.75f, 0.25f, -0.5f;    // Closed -0.125, pucker -0.5, Jaw 1.5
  RetargetOptions opts;
  int64 clamped = 0;
  Retarget(w, opts, n, in, &out, &clamped);
  MatrixF want(2, 3);
  want << 0.375f, 0.75f, 0.5f, 0.0f, 0.0f, 1.0f;
  EXPECT_EQ(out, want);
  EXPECT_EQ(clamped, 3);
  opts.clamp = false;
  clamped = 0;
  Retarget(w, opts, n, in, &out, &clamped);
  want << 0.375f, 0.75f, 0.5f, -0.125f, -0.5f, 1.5f;
  EXPECT_EQ(out, want);
  EXPECT_EQ(clamped, 0);
  opts.clamp = true;
  opts.clamp_min = -0.2f;
  opts.clamp_max = 2.0f;
  Retarget(w, opts, n, in, &out);
  want << 0.375f, 0.75f, 0.5f, -0.125f, -0.2f, 1.5f;
  EXPECT_EQ(out, want);
}

TEST(Retarget, ChecksColumnsFinitenessAndOptions) {
  BscNames n = Names3();
  MatrixD w = RetargetMap::Parse("A jawOpen=1\n", "m").Matrix(n);
  MatrixF out;
  EXPECT_THROW(Retarget(w, RetargetOptions(), n, MatrixF::Zero(2, 2), &out), Error);
  MatrixF in = MatrixF::Zero(3, 3);
  in(2, 1) = std::numeric_limits<float>::quiet_NaN();
  try {
    Retarget(w, RetargetOptions(), n, in, &out);
    FAIL() << "no error";
  } catch (const Error &e) {
    std::string m = e.what();
    EXPECT_NE(m.find("at frame 2, column 1 (mouthClose)"), std::string::npos) << m;
  }
  RetargetOptions bad;
  bad.clamp_min = 1.0f;
  EXPECT_THROW(bad.Validate(), Error);
  bad.clamp_min = -std::numeric_limits<float>::infinity();
  EXPECT_THROW(bad.Validate(), Error);
  RetargetOptions good;
  EXPECT_NO_THROW(good.Validate());
}

}  // namespace
}  // namespace lipkit
