// bsc/bsc-formats-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-formats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

std::string ErrorOf(const std::string &csv, double rate = 60) {
  std::istringstream is(csv);
  LiveLinkTake take;
  try {
    ReadLiveLinkCsv(is, "take.csv", rate, &take);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

TEST(LiveLinkFace, ColumnsAreTheAppLayout) {
  const auto &c = LiveLinkFaceColumns();
  ASSERT_EQ(c.size(), 61u);
  EXPECT_EQ(c[0], "EyeBlinkLeft");
  EXPECT_EQ(c[15], "JawRight");  // the app writes JawRight before JawLeft
  EXPECT_EQ(c[51], "TongueOut");
  EXPECT_EQ(c[60], "RightEyeRoll");
  // Every one of the 51 model shapes has a column.
  BscNames all = BscNames::Read("conf/bsc_names_51.txt");
  for (const std::string &n : all.Names()) {
    bool found = false;
    for (int32 k = 0; k < kLiveLinkNumBlendshapes; ++k)
      found = found || AsciiLower(c[k]) == AsciiLower(n);
    EXPECT_TRUE(found) << n;
  }
}

TEST(LiveLinkFace, TimecodeFormatAndParse) {
  EXPECT_EQ(FormatLiveLinkTimecode(0.0, 60), "00:00:00:00.000");
  EXPECT_EQ(FormatLiveLinkTimecode(1.5, 60), "00:00:01:30.000");
  EXPECT_EQ(FormatLiveLinkTimecode(7 / 60.0, 60), "00:00:00:07.000");
  EXPECT_EQ(FormatLiveLinkTimecode(3723 + 59 / 60.0, 60), "01:02:03:59.000");
  EXPECT_EQ(FormatLiveLinkTimecode(59.99999, 60), "00:00:59:59.999");
  EXPECT_EQ(FormatLiveLinkTimecode(59.999999, 60), "00:01:00:00.000");
  // 29.97 fps counted at 30: frame 1 is 1.001 timecode frames.
  EXPECT_EQ(FormatLiveLinkTimecode(1 / 29.97, 30), "00:00:00:01.001");
  double t;
  std::string why;
  ASSERT_TRUE(ParseLiveLinkTimecode("14:03:52:28.207", 60, &t, &why)) << why;
  EXPECT_NEAR(t, 14 * 3600 + 3 * 60 + 52 + 28.207 / 60, 1e-9);
  ASSERT_TRUE(ParseLiveLinkTimecode("00:00:01:15", 30, &t, &why));
  EXPECT_NEAR(t, 1.5, 1e-12);
  EXPECT_FALSE(ParseLiveLinkTimecode("00:00:01:45.000", 30, &t, &why));
  EXPECT_NE(why.find("timecode rate"), std::string::npos) << why;
  EXPECT_FALSE(ParseLiveLinkTimecode("00:00:01", 60, &t, &why));
  EXPECT_FALSE(ParseLiveLinkTimecode("00:61:01:00", 60, &t, &why));
  EXPECT_FALSE(ParseLiveLinkTimecode("00:00:01:-1", 60, &t, &why));
  for (int64 i = 0; i < 2000; ++i) {
    ASSERT_TRUE(ParseLiveLinkTimecode(FormatLiveLinkTimecode(i / 60.0, 60), 60,
                                      &t, &why));
    EXPECT_NEAR(t, i / 60.0, 1e-9);
  }
}

TEST(LiveLinkFace, ReadResampleAndMapNames) {
  // 30 fps take with two shapes and a rotation, read into 60 fps BSCs.
  std::string csv =
      "Timecode,BlendShapeCount,JawOpen,MouthClose,HeadYaw\r\n"
      "10:00:00:00.000,3,0.0,1.0,5\r\n"
      "10:00:00:01.000,3,0.5,0.5,5\r\n"
      "10:00:00:02.000,3,1.0,0.25,5\r\n";
  std::istringstream is(csv);
  LiveLinkTake take;
  ReadLiveLinkCsv(is, "take.csv", 30, &take);
  ASSERT_EQ(take.values.rows(), 3);
  EXPECT_NEAR(take.times[2] - take.times[0], 2 / 30.0, 1e-9);
  BscNames names({"mouthClose", "jawOpen"}, "names");
  MatrixF bsc;
  LiveLinkTakeToBsc(take, names, 60, "take.csv", &bsc);
  ASSERT_EQ(bsc.rows(), 5);
  MatrixF want(5, 2);
  want << 1.0f, 0.0f, 0.75f, 0.25f, 0.5f, 0.5f, 0.375f, 0.75f, 0.25f, 1.0f;
  EXPECT_TRUE(bsc.isApprox(want, 1e-6f)) << bsc;
  BscNames missing({"jawOpen", "cheekPuff"}, "names");
  EXPECT_THROW(LiveLinkTakeToBsc(take, missing, 60, "take.csv", &bsc), Error);
}

TEST(LiveLinkFace, BadInputNamesFileAndLine) {
  const std::string head = "Timecode,BlendShapeCount,JawOpen,MouthClose\n";
  EXPECT_NE(ErrorOf(head + "00:00:00:00.000,2,0.1\n").find("take.csv:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "00:00:00:00.000,2,0.1\n").find("expected 4"),
            std::string::npos);
  std::string e = ErrorOf("Timecode,BlendShapeCount,JawOpen,LipBite\n");
  EXPECT_NE(e.find("take.csv:1"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown blendshape name 'LipBite'"), std::string::npos)
      << e;
  e = ErrorOf(head + "00:00:00:02.000,2,0.1,0.2\n00:00:00:01.000,2,0.1,0.2\n");
  EXPECT_NE(e.find("take.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("not after"), std::string::npos) << e;
  e = ErrorOf(head + "00:00:00:02.000,2,0.1,0.2\n00:00:00:02.000,2,0.1,0.2\n");
  EXPECT_NE(e.find("not after"), std::string::npos) << e;
  e = ErrorOf(head + "00:00:00:02.000,2,nan,0.2\n");
  EXPECT_NE(e.find("take.csv:2: column 3 (JawOpen)"), std::string::npos) << e;
  e = ErrorOf(head + "00:00:00:02.000,61,0.1,0.2\n");
  EXPECT_NE(e.find("BlendShapeCount"), std::string::npos) << e;
  EXPECT_NE(ErrorOf("Frame,JawOpen\n").find("header"), std::string::npos);
  EXPECT_NE(ErrorOf(head).find("no frames"), std::string::npos);
  EXPECT_NE(ErrorOf("Timecode,BlendShapeCount,JawOpen,jawopen\n").find("twice"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(head + "00:00:00:02.000,2,0.1,0.2\n"), "");
}

TEST(LiveLinkFace, WriteThenReadGivesTheSameCurves) {
  BscNames names = BscNames::Read("conf/bsc_names_speech32.txt");
  MatrixF bsc(90, 32);
  for (int64 i = 0; i < bsc.size(); ++i)
    bsc.data()[i] = 0.5f + 0.5f * std::sin(0.37f * i);
  std::stringstream ss;
  WriteLiveLinkCsv(bsc, names, 60, 60, 0.0, ss);
  std::string text = ss.str();
  EXPECT_EQ(text.substr(0, 40), "Timecode,BlendShapeCount,EyeBlinkLeft,Ey");
  EXPECT_NE(text.find("\n00:00:01:29.000,61,0,"), std::string::npos);
  LiveLinkTake take;
  ReadLiveLinkCsv(ss, "round-trip", 60, &take);
  EXPECT_EQ(take.columns.size(), 61u);
  MatrixF back;
  LiveLinkTakeToBsc(take, names, 60, "round-trip", &back);
  ASSERT_EQ(back.rows(), 90);
  EXPECT_TRUE(back == bsc);  // shortest round-trip text, exact frame times
  BscNames odd({"jawOpen", "lipBite"}, "odd");
  std::ostringstream os;
  EXPECT_THROW(WriteLiveLinkCsv(MatrixF::Zero(2, 2), odd, 60, 60, 0, os),
               Error);
}

TEST(BscFormats, PlainCsvAndJson) {
  BscNames names({"jawOpen", "mouthClose"}, "names");
  MatrixF bsc(2, 2);
  bsc << 0.1f, 0.0f, 1.0f, 0.25f;
  std::ostringstream csv;
  WriteBscCsv(bsc, names, 60, csv);
  EXPECT_EQ(csv.str(),
            "frame,time,jawOpen,mouthClose\n0,0.000000,0.1,0\n"
            "1,0.016667,1,0.25\n");
  std::ostringstream js;
  WriteBscJson("utt\"1", bsc, names, 60, js);
  EXPECT_EQ(js.str(),
            "{\"key\":\"utt\\\"1\",\"frame_rate\":60.0,\"num_frames\":2,"
            "\"duration\":0.03333333333333333,\"names\":[\"jawOpen\","
            "\"mouthClose\"],\"frames\":[[0.1,0.0],[1.0,0.25]]}\n");
  nlohmann::json parsed = nlohmann::json::parse(js.str());
  EXPECT_EQ(parsed["frames"][1][1].get<double>(), 0.25);
  EXPECT_EQ(FloatToShortestString(0.1f), "0.1");
  EXPECT_EQ(FloatToShortestString(5e-4f), "0.0005");
  EXPECT_EQ(std::stof(FloatToShortestString(1.0f / 3)), 1.0f / 3);
}

TEST(BscFormats, ResampleKeepsSamplesOnFrameTimes) {
  std::vector<double> times = {2.0, 2.0 + 1 / 60.0, 2.0 + 2 / 60.0};
  MatrixF v(3, 1);
  v << 0.3f, 0.7f, 0.2f;
  MatrixF out;
  ResampleLinear(times, v, 60, &out);
  EXPECT_TRUE(out == v);
  ResampleLinear(times, v, 24, &out);  // 0, 1/24 s
  ASSERT_EQ(out.rows(), 1);
  ResampleLinear({5.0}, MatrixF::Constant(1, 2, 0.5f), 60, &out);
  EXPECT_EQ(out.rows(), 1);
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

// Lines where the app lost the face ('<timecode>,0') are kept apart; the
// gap is interpolated or held, and the ends hold the nearest tracked line.
TEST(LiveLinkFace, LostTrackingLinesAreFilled) {
  const std::string header = "Timecode,BlendShapeCount,JawOpen\n";
  std::istringstream is(header +
                        "00:00:00:00.000,0\n"      // lost before the first
                        "00:00:00:01.000,1,0.2\n"
                        "00:00:00:02.000,0\n"      // an inner gap of two
                        "00:00:00:03.000,0\n"
                        "00:00:00:04.000,1,0.8\n"
                        "00:00:00:05.000,0\n");    // lost after the last
  LiveLinkTake take;
  ReadLiveLinkCsv(is, "t.csv", 10.0, &take);
  ASSERT_EQ(take.times.size(), 2u);
  ASSERT_EQ(take.lost_times.size(), 4u);
  LiveLinkTake held = take, interp = take;
  FillLostLiveLinkRows(LostRowFill::kHold, &held);
  FillLostLiveLinkRows(LostRowFill::kInterpolate, &interp);
  MatrixF h, i;
  ResampleLinear(held.times, held.values, 10.0, &h);
  ResampleLinear(interp.times, interp.values, 10.0, &i);
  ASSERT_EQ(h.rows(), 6);
  ASSERT_EQ(i.rows(), 6);
  const float want_h[] = {0.2f, 0.2f, 0.2f, 0.2f, 0.8f, 0.8f};
  const float want_i[] = {0.2f, 0.2f, 0.4f, 0.6f, 0.8f, 0.8f};
  for (int t = 0; t < 6; ++t) {
    EXPECT_NEAR(h(t, 0), want_h[t], 1e-6) << t;
    EXPECT_NEAR(i(t, 0), want_i[t], 1e-6) << t;
  }
  EXPECT_TRUE(held.lost_times.empty());
  // A take that lost the face on every line is an error saying so.
  std::istringstream all_lost(header + "00:00:00:00.000,0\n00:00:00:01.000,0\n");
  try {
    ReadLiveLinkCsv(all_lost, "lost.csv", 10.0, &take);
    ADD_FAILURE() << "accepted a take without a tracked line";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("lost.csv: tracking was lost on all 2 lines"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lipkit
