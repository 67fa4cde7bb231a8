// bsc/bsc-mouth-shapes-test.cc
//
// Tolerances: cue times are whole centiseconds and frame counts integers,
// both compared exactly; writer output is compared byte for byte with
// hand-written text (Rhubarb's own examples from its README); distances
// to the poses are sums of squares of two-decimal numbers, compared within
// 1e-12.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-mouth-shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

// Runs from the repository root (tests/run_unit.sh does).
const char *kTable = "conf/mouth_shapes_arkit.txt";

using S = MouthShape;

std::string TableError(const std::string &text) {
  try {
    MouthShapeTable::Parse(text, "shapes.txt");
  } catch (const Error &e) {
    return e.what();
  }
  return "no error";
}

std::string ExtendedError(const std::string &letters) {
  try {
    MouthShapeSet::FromExtended(letters);
  } catch (const Error &e) {
    return e.what();
  }
  return "no error";
}

// A minimal table: one pose per basic shape on jawOpen/mouthClose/
// mouthPucker, X neutral.
const char *kSmallTable =
    "X\n"
    "A mouthClose=0.5\n"
    "B jawOpen=0.1\n"
    "C jawOpen=0.4\n"
    "D jawOpen=0.7\n"
    "E jawOpen=0.4 mouthPucker=0.3\n"
    "F jawOpen=0.1 mouthPucker=0.7\n";

TEST(MouthShape, LettersAndRhubarbsBasicStandIns) {
  EXPECT_EQ(MouthShapeLetter(S::A), 'A');
  EXPECT_EQ(MouthShapeLetter(S::H), 'H');
  EXPECT_EQ(MouthShapeLetter(S::X), 'X');
  S s;
  EXPECT_TRUE(MouthShapeFromLetter('X', &s));
  EXPECT_EQ(s, S::X);
  EXPECT_FALSE(MouthShapeFromLetter('I', &s));
  EXPECT_FALSE(MouthShapeFromLetter('a', &s));
  // rhubarb/src/animation/animationRules.cpp, getBasicShape.
  EXPECT_EQ(BasicMouthShape(S::G), S::A);
  EXPECT_EQ(BasicMouthShape(S::H), S::C);
  EXPECT_EQ(BasicMouthShape(S::X), S::A);
  EXPECT_EQ(BasicMouthShape(S::D), S::D);
}

TEST(MouthShapeSet, ExtendedShapesAsRhubarbTakesThem) {
  MouthShapeSet all;
  EXPECT_EQ(all.ExtendedLetters(), "GHX");
  MouthShapeSet basic = MouthShapeSet::FromExtended("");
  EXPECT_EQ(basic.ExtendedLetters(), "");
  EXPECT_TRUE(basic.Has(S::F));
  EXPECT_FALSE(basic.Has(S::X));
  EXPECT_EQ(basic.Convert(S::X), S::A);
  EXPECT_EQ(basic.Convert(S::H), S::C);
  // Any order and case, as Rhubarb's parser (lower-cased lookup).
  MouthShapeSet gx = MouthShapeSet::FromExtended("xg");
  EXPECT_EQ(gx.ExtendedLetters(), "GX");
  EXPECT_EQ(gx.Convert(S::H), S::C);
  EXPECT_EQ(gx.Convert(S::G), S::G);
  EXPECT_NE(ExtendedError("GQ").find("'Q' is no mouth shape"),
            std::string::npos);
  EXPECT_NE(ExtendedError("A").find("'A' is a basic shape, always used"),
            std::string::npos);
  EXPECT_NE(ExtendedError("GHG").find("names G twice"), std::string::npos);
}

TEST(MouthShapeTable, ShippedTableGivesEachPoseItsShape) {
  MouthShapeTable t = MouthShapeTable::Read(kTable);
  ASSERT_EQ(t.NumPoses(), 35);
  for (S s : {S::A, S::B, S::C, S::D, S::E, S::F, S::G, S::X})
    EXPECT_TRUE(t.HasPoseFor(s)) << MouthShapeLetter(s);
  EXPECT_FALSE(t.HasPoseFor(S::H));  // no tongue in ARKit's mouth shapes
  EXPECT_EQ(t.Labels()[0], "A:P");
  EXPECT_EQ(t.Labels().back(), "X:SIL");
  // Every pose, as a frame, is at distance 0 from itself and takes its
  // shape (no pose of another shape coincides with it).
  BscNames names(t.Shapes());
  MouthShapeClassifier c(t, names);
  EXPECT_TRUE(c.MissingShapes().empty());
  MatrixF frames = t.Poses().transpose().cast<float>();
  MatrixD cost;
  c.Costs(frames, MouthShapeSet(), &cost);
  std::vector<S> shapes = CheapestShapes(cost);
  for (int32 p = 0; p < t.NumPoses(); ++p) {
    EXPECT_EQ(shapes[p], t.PoseShapes()[p]) << t.Labels()[p];
    // float rounding of two-decimal weights: well below 1e-6.
    EXPECT_NEAR(cost(p, static_cast<int>(t.PoseShapes()[p])), 0.0, 1e-6);
  }
}

TEST(MouthShapeTable, ParseErrorsNameTheLineAndWhat) {
  EXPECT_NE(TableError("X\nQ jawOpen=0.1\n").find(
                "shapes.txt:2: expected a mouth shape A-H or X"),
            std::string::npos);
  EXPECT_NE(TableError("X\nb:IY jawOpen=0.1\n").find(
                "got 'b:IY' (shape letters are upper case: 'B:IY')"),
            std::string::npos);
  EXPECT_NE(TableError("BX jawOpen=0.1\n").find("got 'BX'"),
            std::string::npos);
  EXPECT_NE(TableError("B: jawOpen=0.1\n").find("got 'B:'"),
            std::string::npos);
  EXPECT_NE(TableError("X\nA jawOpne=0.1\n").find(
                "shapes.txt:2: pose 'A': unknown ARKit blendshape 'jawOpne'"),
            std::string::npos);
  EXPECT_NE(TableError("A JawOpen=0.1\n").find("(did you mean 'jawOpen'?)"),
            std::string::npos);
  EXPECT_NE(TableError("A:P jawOpen=1.5\n").find(
                "pose 'A:P': weight of 'jawOpen' must be in [0, 1], got 1.5"),
            std::string::npos);
  EXPECT_NE(TableError("A:P jawOpen=0.1\nA:P jawOpen=0.2\n").find(
                "shapes.txt:2: pose 'A:P' is already on line 1"),
            std::string::npos);
  // Basic shapes are required, extended ones are not.
  EXPECT_NE(TableError("X\nA mouthClose=0.5\nB jawOpen=0.1\nC jawOpen=0.4\n"
                       "D jawOpen=0.7\nE mouthPucker=0.3\n")
                .find("no pose for the basic mouth shape F"),
            std::string::npos);
  EXPECT_EQ(TableError(kSmallTable), "no error");
}

TEST(MouthShapeClassifier, NearestPoseWithMissingAndIgnoredShapes) {
  MouthShapeTable t = MouthShapeTable::Parse(kSmallTable, "small");
  // The input has jawOpen and an eye, but no mouthClose or mouthPucker.
  BscNames names({"eyeBlinkLeft", "jawOpen"});
  MouthShapeClassifier c(t, names);
  EXPECT_EQ(c.MissingShapes(),
            (std::vector<std::string>{"mouthClose", "mouthPucker"}));
  EXPECT_EQ(c.IgnoredShapes(), (std::vector<std::string>{"eyeBlinkLeft"}));
  EXPECT_EQ(c.NumUsedShapes(), 1);
  MatrixF f(4, 2);
  f << 0.9, 0.0,   // eyes do not count: X
       0.0, 0.12,  // B
       0.0, 0.3,   // nearer C (0.4) than B (0.1)
       0.0, 0.8;   // D
  MatrixD cost;
  c.Costs(f, MouthShapeSet(), &cost);
  EXPECT_EQ(CheapestShapes(cost),
            (std::vector<S>{S::X, S::B, S::C, S::D}));
  EXPECT_NEAR(cost(0, static_cast<int>(S::A)), 0.5, 1e-12);
  // E's pose is jawOpen 0.4, mouthPucker 0.3: the missing pucker is 0.
  EXPECT_NEAR(cost(2, static_cast<int>(S::E)),
              std::sqrt(0.1 * 0.1 + 0.3 * 0.3), 1e-7);
  // No G or H pose: infinite cost.
  EXPECT_TRUE(std::isinf(cost(0, static_cast<int>(S::G))));
  // Without X, the neutral face is A's (its cost the nearer of A and X).
  c.Costs(f, MouthShapeSet::FromExtended("GH"), &cost);
  EXPECT_EQ(CheapestShapes(cost)[0], S::A);
  EXPECT_NEAR(cost(0, static_cast<int>(S::A)), 0.0, 1e-12);
  EXPECT_TRUE(std::isinf(cost(0, static_cast<int>(S::X))));
}

TEST(MouthShapeClassifier, ChecksColumnsAndFiniteness) {
  MouthShapeTable t = MouthShapeTable::Parse(kSmallTable, "small");
  BscNames names({"jawOpen", "mouthClose"});
  MouthShapeClassifier c(t, names);
  MatrixD cost;
  MatrixF three = MatrixF::Zero(2, 3);
  try {
    c.Costs(three, MouthShapeSet(), &cost);
    ADD_FAILURE() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("3 columns, but the names have 2"),
              std::string::npos);
  }
  MatrixF f = MatrixF::Zero(3, 2);
  f(2, 1) = std::numeric_limits<float>::quiet_NaN();
  try {
    c.Costs(f, MouthShapeSet(), &cost);
    ADD_FAILURE() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find(
                  "non-finite value nan at frame 2, column 1 (mouthClose)"),
              std::string::npos);
  }
}

TEST(MouthRuns, CheapestTiesGoToTheFirstAndRunsMerge) {
  MatrixD cost = MatrixD::Constant(3, kNumMouthShapes, 1.0);
  cost(0, static_cast<int>(S::C)) = 0.5;
  cost(1, static_cast<int>(S::C)) = 0.5;
  cost(2, static_cast<int>(S::A)) = 0.0;
  cost(2, static_cast<int>(S::B)) = 0.0;
  std::vector<S> f = CheapestShapes(cost);
  EXPECT_EQ(f, (std::vector<S>{S::C, S::C, S::A}));
  EXPECT_EQ(MergeMouthRuns(f),
            (std::vector<MouthRun>{{S::C, 0, 2}, {S::A, 2, 3}}));
  EXPECT_TRUE(MergeMouthRuns({}).empty());
}

// Costs of n frames, all 1 (every neighbour as near as the other).
MatrixD FlatCost(int32 n) { return MatrixD::Constant(n, kNumMouthShapes, 1.0); }

TEST(EnforceMinHold, ShortRunsGoToTheNearerNeighbour) {
  // A x5, B x1, C x5; B's frame is nearer C's pose than A's.
  std::vector<MouthRun> runs{{S::A, 0, 5}, {S::B, 5, 6}, {S::C, 6, 11}};
  MatrixD cost = FlatCost(11);
  cost(5, static_cast<int>(S::C)) = 0.2;
  cost(5, static_cast<int>(S::A)) = 0.6;
  EXPECT_EQ(EnforceMinHold(runs, cost, 3),
            (std::vector<MouthRun>{{S::A, 0, 5}, {S::C, 5, 11}}));
  // On a tie, the earlier neighbour.
  EXPECT_EQ(EnforceMinHold(runs, FlatCost(11), 3),
            (std::vector<MouthRun>{{S::A, 0, 6}, {S::C, 6, 11}}));
  // A flicker between equal neighbours joins all three.
  std::vector<MouthRun> aba{{S::A, 0, 4}, {S::D, 4, 5}, {S::A, 5, 9}};
  EXPECT_EQ(EnforceMinHold(aba, FlatCost(9), 3),
            (std::vector<MouthRun>{{S::A, 0, 9}}));
  // Short runs at the ends go to their only neighbour.
  std::vector<MouthRun> ends{{S::X, 0, 1}, {S::B, 1, 6}, {S::X, 6, 8}};
  EXPECT_EQ(EnforceMinHold(ends, FlatCost(8), 3),
            (std::vector<MouthRun>{{S::B, 0, 8}}));
  // The shortest goes first: B (1 frame) joins C, then D (2) is still
  // short and joins the now longer C run (nearer to its frames than A).
  std::vector<MouthRun> chain{
      {S::A, 0, 4}, {S::D, 4, 6}, {S::B, 6, 7}, {S::C, 7, 11}};
  MatrixD c2 = FlatCost(11);
  c2(6, static_cast<int>(S::C)) = 0.0;
  c2(4, static_cast<int>(S::C)) = 0.1;
  c2(5, static_cast<int>(S::C)) = 0.1;
  EXPECT_EQ(EnforceMinHold(chain, c2, 3),
            (std::vector<MouthRun>{{S::A, 0, 4}, {S::C, 4, 11}}));
  // Everything shorter than the hold: one run.
  std::vector<MouthRun> tiny{{S::A, 0, 1}, {S::B, 1, 2}};
  EXPECT_EQ(EnforceMinHold(tiny, FlatCost(2), 3).size(), 1u);
  // A hold of 0 or 1 frame changes nothing.
  EXPECT_EQ(EnforceMinHold(chain, c2, 1), chain);
  EXPECT_EQ(EnforceMinHold(chain, c2, 0), chain);
}

TEST(EnforceMinHold, RandomLabellingsMeetTheHold) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> shape(0, kNumMouthShapes - 1);
  std::uniform_int_distribution<int> len(1, 6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<S> frames;
    int n = 1 + trial % 60;
    while (static_cast<int>(frames.size()) < n) {
      S s = static_cast<S>(shape(rng));
      for (int k = len(rng); k > 0 && static_cast<int>(frames.size()) < n; --k)
        frames.push_back(s);
    }
    MatrixD cost(n, kNumMouthShapes);
    for (int t = 0; t < n; ++t)
      for (int s = 0; s < kNumMouthShapes; ++s) cost(t, s) = u(rng);
    const int32 min_frames = 1 + trial % 5;
    std::vector<MouthRun> in = MergeMouthRuns(frames);
    std::vector<MouthRun> out = EnforceMinHold(in, cost, min_frames);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.front().begin, 0);
    EXPECT_EQ(out.back().end, n);
    for (size_t i = 0; i < out.size(); ++i) {
      if (out.size() > 1) {
        EXPECT_GE(out[i].end - out[i].begin, min_frames);
      }
      if (i > 0) {
        EXPECT_EQ(out[i].begin, out[i - 1].end);
        EXPECT_NE(out[i].shape, out[i - 1].shape);
      }
    }
    // Frames of runs that were long enough keep their shape.
    for (const MouthRun &r : in) {
      if (r.end - r.begin < min_frames) continue;
      for (const MouthRun &o : out) {
        if (o.begin <= r.begin && r.end <= o.end) {
          EXPECT_EQ(o.shape, r.shape) << "trial " << trial;
        }
      }
    }
  }
}

TEST(MouthCues, CentisecondsAndHoldFrames) {
  EXPECT_EQ(MinHoldFrames(0.05, 60), 3);
  EXPECT_EQ(MinHoldFrames(0.05, 30), 2);
  EXPECT_EQ(MinHoldFrames(0.1, 29.97), 3);
  EXPECT_EQ(MinHoldFrames(0, 60), 0);
  EXPECT_EQ(FrameToCentiseconds(0, 60), 0);
  EXPECT_EQ(FrameToCentiseconds(1, 60), 1);    // 1.67 cs, truncated
  EXPECT_EQ(FrameToCentiseconds(3, 60), 5);
  EXPECT_EQ(FrameToCentiseconds(29, 100), 29);  // not 28 by 0.29 * 100
  EXPECT_EQ(FrameToCentiseconds(900, 29.97), 3003);
  EXPECT_EQ(FormatCentiseconds(0), "0.00");
  EXPECT_EQ(FormatCentiseconds(5), "0.05");
  EXPECT_EQ(FormatCentiseconds(12345), "123.45");
}

TEST(MouthCues, RunsBecomeCuesAndEmptyOnesGo) {
  std::vector<MouthRun> runs{{S::X, 0, 3}, {S::D, 3, 16}, {S::C, 16, 19}};
  EXPECT_EQ(RunsToCues(runs, 60),
            (std::vector<MouthCue>{{S::X, 0, 5}, {S::D, 5, 26},
                                   {S::C, 26, 31}}));
  // At 250 fps a one-frame run can fall inside one centisecond: it is
  // dropped and its equal neighbours join.
  std::vector<MouthRun> fast{{S::B, 0, 3}, {S::C, 3, 4}, {S::B, 4, 10}};
  EXPECT_EQ(RunsToCues(fast, 250), (std::vector<MouthCue>{{S::B, 0, 4}}));
  EXPECT_TRUE(RunsToCues({}, 60).empty());
}

// Rhubarb's README ("Output formats"): the output for a recording of a
// person saying 'Hi'.
RhubarbAnimation HiAnimation() {
  RhubarbAnimation a;
  a.cues = {{S::X, 0, 5}, {S::D, 5, 27}, {S::C, 27, 31}, {S::B, 31, 43},
            {S::X, 43, 47}};
  a.duration = 47;
  a.sound_file = "C:\\Users\\Daniel\\Desktop\\av\\hi\\hi.wav";
  return a;
}

TEST(RhubarbWriters, ReproduceRhubarbsReadmeExamples) {
  std::ostringstream tsv, xml, json;
  WriteRhubarbTsv(HiAnimation(), tsv);
  EXPECT_EQ(tsv.str(),
            "0.00\tX\n0.05\tD\n0.27\tC\n0.31\tB\n0.43\tX\n0.47\tX\n");
  WriteRhubarbXml(HiAnimation(), xml);
  EXPECT_EQ(xml.str(),
            "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
            "<rhubarbResult>\n"
            "  <metadata>\n"
            "    <soundFile>C:\\Users\\Daniel\\Desktop\\av\\hi\\hi.wav"
            "</soundFile>\n"
            "    <duration>0.47</duration>\n"
            "  </metadata>\n"
            "  <mouthCues>\n"
            "    <mouthCue start=\"0.00\" end=\"0.05\">X</mouthCue>\n"
            "    <mouthCue start=\"0.05\" end=\"0.27\">D</mouthCue>\n"
            "    <mouthCue start=\"0.27\" end=\"0.31\">C</mouthCue>\n"
            "    <mouthCue start=\"0.31\" end=\"0.43\">B</mouthCue>\n"
            "    <mouthCue start=\"0.43\" end=\"0.47\">X</mouthCue>\n"
            "  </mouthCues>\n"
            "</rhubarbResult>\n");
  WriteRhubarbJson(HiAnimation(), json);
  EXPECT_EQ(json.str(),
            "{\n"
            "  \"metadata\": {\n"
            "    \"soundFile\": "
            "\"C:\\\\Users\\\\Daniel\\\\Desktop\\\\av\\\\hi\\\\hi.wav\",\n"
            "    \"duration\": 0.47\n"
            "  },\n"
            "  \"mouthCues\": [\n"
            "    { \"start\": 0.00, \"end\": 0.05, \"value\": \"X\" },\n"
            "    { \"start\": 0.05, \"end\": 0.27, \"value\": \"D\" },\n"
            "    { \"start\": 0.27, \"end\": 0.31, \"value\": \"C\" },\n"
            "    { \"start\": 0.31, \"end\": 0.43, \"value\": \"B\" },\n"
            "    { \"start\": 0.43, \"end\": 0.47, \"value\": \"X\" }\n"
            "  ]\n"
            "}\n");
}

TEST(RhubarbWriters, EmptyAnimationAndNoX) {
  // Rhubarb's exporters: no cues gives one zero-length closed mouth (json,
  // xml) and TSV only its end line; without X the closed mouth is A.
  RhubarbAnimation a;
  a.sound_file = "u1";
  a.shapes = MouthShapeSet::FromExtended("G");
  std::ostringstream tsv, json, xml;
  WriteRhubarbTsv(a, tsv);
  EXPECT_EQ(tsv.str(), "0.00\tA\n");
  WriteRhubarbJson(a, json);
  EXPECT_NE(json.str().find(
                "  \"mouthCues\": [\n"
                "    { \"start\": 0.00, \"end\": 0.00, \"value\": \"A\" }\n"
                "  ]\n}\n"),
            std::string::npos);
  a.sound_file = "";
  WriteRhubarbXml(a, xml);
  EXPECT_NE(xml.str().find("    <soundFile/>\n"), std::string::npos);
  EXPECT_NE(xml.str().find(
                "    <mouthCue start=\"0.00\" end=\"0.00\">A</mouthCue>\n"),
            std::string::npos);
}

TEST(RhubarbWriters, EscapesAsRhubarbAndBoost) {
  EXPECT_EQ(EscapeRhubarbJson("a\"b\\c/d"), "a\\\"b\\\\c/d");
  EXPECT_EQ(EscapeRhubarbJson("\t\n\r\b\f"), "\\t\\n\\r\\b\\f");
  EXPECT_EQ(EscapeRhubarbJson(std::string("\x01\x7f", 2)), "\\u0001\x7f");
  EXPECT_EQ(EscapeRhubarbJson("caf\xc3\xa9"), "caf\\u00e9");
  EXPECT_EQ(EscapeRhubarbJson("\xe2\x82\xac"), "\\u20ac");
  EXPECT_EQ(EscapeRhubarbJson("\xf0\x9f\x98\x80"), "\\ud83d\\ude00");
  for (const char *bad : {"\xff", "\xc0\x80", "\xe2\x82", "\xed\xa0\x80",
                          "\xc3("})
    EXPECT_THROW(EscapeRhubarbJson(bad), Error) << bad;
  EXPECT_EQ(EscapeRhubarbXml("a<b>&\"c'd"), "a&lt;b&gt;&amp;&quot;c&apos;d");
  EXPECT_EQ(EscapeRhubarbXml("a\tb\nc"), "a&#9;b&#10;c");
  EXPECT_EQ(EscapeRhubarbXml("   "), "&#32;  ");
  EXPECT_EQ(EscapeRhubarbXml("caf\xc3\xa9"), "caf\xc3\xa9");
}

}  // namespace
}  // namespace lipkit
