// bsc/bsc-names-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-names.h"

#include <gtest/gtest.h>

#include "base/log.h"

namespace lipkit {
namespace {

// Runs from the repository root (tests/run_unit.sh does).
TEST(BscNames, ShippedFilesHaveArkitNamesInOrder) {
  BscNames all = BscNames::Read("conf/bsc_names_51.txt");
  BscNames speech = BscNames::Read("conf/bsc_names_speech32.txt");
  ASSERT_EQ(all.Dim(), 51);
  ASSERT_EQ(speech.Dim(), 32);
  EXPECT_EQ(all.Name(0), "eyeBlinkLeft");
  EXPECT_EQ(all.Name(17), "jawOpen");
  EXPECT_EQ(all.Name(50), "noseSneerRight");
  EXPECT_EQ(all.Index("tongueOut"), -1);
  // The speech subset keeps the relative order of the full list.
  int32 prev = -1;
  for (int32 j = 0; j < speech.Dim(); ++j) {
    int32 k = all.Index(speech.Name(j));
    ASSERT_GE(k, 0) << speech.Name(j);
    EXPECT_GT(k, prev) << speech.Name(j);
    prev = k;
  }
  EXPECT_EQ(speech.Index("mouthPucker"), 6);
  EXPECT_EQ(speech.Index("eyeBlinkLeft"), -1);
}

TEST(BscNames, ParsesCommentsAndBlankLines) {
  BscNames n =
      BscNames::Parse("# header\n\njawOpen  # the jaw\n mouthClose\n", "test");
  ASSERT_EQ(n.Dim(), 2);
  EXPECT_EQ(n.Name(1), "mouthClose");
  EXPECT_EQ(n.Index("mouthClose"), 1);
  EXPECT_EQ(n.IndexIgnoreCase("MouthClose"), 1);
  EXPECT_EQ(n.Index("MouthClose"), -1);
}

TEST(BscNames, DuplicateNameIsAnErrorNamingTheLine) {
  try {
    BscNames::Parse("jawOpen\nmouthClose\njawOpen\n", "names.txt");
    FAIL() << "no error";
  } catch (const Error &e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("names.txt:3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("duplicate"), std::string::npos) << msg;
    EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
  }
}

TEST(BscNames, BadLinesAreErrors) {
  EXPECT_THROW(BscNames::Parse("jawOpen mouthClose\n", "f"), Error);
  EXPECT_THROW(BscNames::Parse("# nothing\n", "f"), Error);
  EXPECT_THROW(BscNames::Parse("jaw,Open\n", "f"), Error);
  EXPECT_THROW(BscNames::Parse("jawOpen\nJawOpen\n", "f"), Error);
  EXPECT_THROW(BscNames::Read("/nonexistent/names.txt"), Error);
}

TEST(BscNames, UnknownNameErrorSuggestsCase) {
  BscNames n({"jawOpen", "mouthPucker"}, "names.txt");
  EXPECT_EQ(n.IndexOrError("mouthPucker", "--x"), 1);
  try {
    n.IndexOrError("MouthPucker", "--extra-scale-names");
    FAIL() << "no error";
  } catch (const Error &e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("--extra-scale-names"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unknown blendshape name 'MouthPucker'"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("did you mean 'mouthPucker'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("names.txt"), std::string::npos) << msg;
  }
}

TEST(BscNames, IndicesRejectRepeats) {
  BscNames n({"a", "b", "c"}, "t");
  EXPECT_EQ(n.Indices({"c", "a"}, "w"), (std::vector<int32>{2, 0}));
  EXPECT_THROW(n.Indices({"a", "a"}, "w"), Error);
  EXPECT_THROW(n.Indices({"d"}, "w"), Error);
}

TEST(BscNames, SplitNameList) {
  EXPECT_EQ(SplitNameList("mouthPucker, mouthFunnel"),
            (std::vector<std::string>{"mouthPucker", "mouthFunnel"}));
  EXPECT_TRUE(SplitNameList("").empty());
  EXPECT_THROW(SplitNameList("a,,b"), Error);
}

TEST(BscNames, ColumnMapFindsEachTargetNameOrMinusOne) {
  BscNames from({"jawOpen", "mouthClose", "mouthPucker"}, "from");
  BscNames to({"eyeBlinkLeft", "mouthPucker", "jawOpen"}, "to");
  EXPECT_EQ(ColumnMap(from, to), (std::vector<int32>{-1, 2, 0}));
  EXPECT_EQ(ColumnMap(to, to), (std::vector<int32>{0, 1, 2}));
  MatrixF in(2, 3), out;
  in << 1, 2, 3, 4, 5, 6;
  MapColumns(in, ColumnMap(from, to), -1.0f, &out);
  MatrixF want(2, 3);
  want << -1, 3, 1, -1, 6, 4;
  EXPECT_EQ(out, want);
}

}  // namespace
}  // namespace lipkit
