// util/text-utils-test.cc
#include "util/text-utils.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "base/log.h"

namespace lipkit {
namespace {

TEST(TextUtils, ConvertIntegerRejectsJunkAndOverflow) {
  int32 i;
  EXPECT_TRUE(ConvertStringToInteger(" -12 ", &i));
  EXPECT_EQ(i, -12);
  EXPECT_TRUE(ConvertStringToInteger("2147483647", &i));
  EXPECT_EQ(i, std::numeric_limits<int32>::max());
  EXPECT_FALSE(ConvertStringToInteger("2147483648", &i));
  EXPECT_FALSE(ConvertStringToInteger("12a", &i));
  EXPECT_FALSE(ConvertStringToInteger("", &i));
  EXPECT_FALSE(ConvertStringToInteger("1.5", &i));
  uint32 u;
  EXPECT_FALSE(ConvertStringToInteger("-1", &u));
}

TEST(TextUtils, ConvertRealHandlesSpecialValues) {
  float f;
  EXPECT_TRUE(ConvertStringToReal("1e-3", &f));
  EXPECT_FLOAT_EQ(f, 1e-3f);
  EXPECT_TRUE(ConvertStringToReal("-inf", &f));
  EXPECT_TRUE(std::isinf(f) && f < 0);
  EXPECT_TRUE(ConvertStringToReal("nan", &f));
  EXPECT_TRUE(std::isnan(f));
  EXPECT_FALSE(ConvertStringToReal("1.0x", &f));
  EXPECT_FALSE(ConvertStringToReal("", &f));
  double d;
  EXPECT_FALSE(ConvertStringToReal("1e999", &d));
}

TEST(TextUtils, SplitAndTrim) {
  std::vector<std::string> v;
  SplitStringToVector("a,,b", ",", false, &v);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1], "");
  SplitStringToVector("  a  b ", " ", true, &v);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], "b");
  std::string s = " \t x y \n";
  Trim(&s);
  EXPECT_EQ(s, "x y");
  std::string first, rest;
  SplitFirstToken("utt1  sox a.wav -t wav - |  ", &first, &rest);
  EXPECT_EQ(first, "utt1");
  EXPECT_EQ(rest, "sox a.wav -t wav - |");
}

TEST(TextUtils, IsToken) {
  EXPECT_TRUE(IsToken("utt_1-a"));
  EXPECT_FALSE(IsToken(""));
  EXPECT_FALSE(IsToken("a b"));
  EXPECT_FALSE(IsToken(std::string("a\0b", 3)));
}

TEST(TextUtils, ParseIndexList) {
  EXPECT_EQ(ParseIndexList("48:51", "x"), (std::vector<int32>{48, 49, 50, 51}));
  EXPECT_EQ(ParseIndexList("61,64", "x"), (std::vector<int32>{61, 64}));
  EXPECT_EQ(ParseIndexList("7", "x"), (std::vector<int32>{7}));
  EXPECT_THROW(ParseIndexList("5:3", "x"), Error);
  EXPECT_THROW(ParseIndexList("a,1", "x"), Error);
  EXPECT_THROW(ParseIndexList("1,,2", "x"), Error);
  EXPECT_THROW(ParseIndexList("-1", "x"), Error);
  EXPECT_EQ(ParseIndexList("0,2,5:7", "x"), (std::vector<int32>{0, 2, 5, 6, 7}));
  EXPECT_TRUE(ParseIndexList("", "x").empty());
}

}  // namespace
TEST(TextUtils, ContentLinesDropCommentsAndBlankLines) {
  const std::vector<ContentLine> c =
      ContentLines("# header\n\n  jawOpen  # a comment\nPP a=1\tb=0.5\r\n   \n#\n");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].line_no, 3);
  EXPECT_EQ(c[0].text, "jawOpen");
  EXPECT_EQ(c[0].fields, std::vector<std::string>({"jawOpen"}));
  EXPECT_EQ(c[1].line_no, 4);
  EXPECT_EQ(c[1].fields, std::vector<std::string>({"PP", "a=1", "b=0.5"}));
  EXPECT_TRUE(ContentLines("").empty());
  EXPECT_TRUE(ContentLines("# only\n\n").empty());
}

TEST(TextUtils, SplitStringToIntegers) {
  std::vector<int32> v;
  EXPECT_TRUE(SplitStringToIntegers("1:2:30", ":", true, &v));
  EXPECT_EQ(v, std::vector<int32>({1, 2, 30}));
  EXPECT_TRUE(SplitStringToIntegers("-8,0,8", ",", false, &v));
  EXPECT_EQ(v, std::vector<int32>({-8, 0, 8}));
  EXPECT_FALSE(SplitStringToIntegers("1,,2", ",", false, &v));  // an empty field
  EXPECT_TRUE(v.empty());
  EXPECT_TRUE(SplitStringToIntegers("1::2", ":", true, &v));
  EXPECT_EQ(v, std::vector<int32>({1, 2}));
  EXPECT_FALSE(SplitStringToIntegers("1:a", ":", true, &v));
  EXPECT_TRUE(SplitStringToIntegers("", ":", true, &v));
  EXPECT_TRUE(v.empty());
}

}  // namespace lipkit
