// face/png-io-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/png-io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "base/log.h"

namespace lipkit {

class PngTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/lk-png-XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    for (auto f : {"/a.png", "/b.png"}) unlink((dir_ + f).c_str());
    rmdir(dir_.c_str());
  }
  std::string dir_;
};

TEST_F(PngTest, Depth16RoundTripIsExact) {
  DepthImage img;
  img.Resize(37, 11, 1);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = static_cast<uint16>((i * 7919) % 65536);
  WritePng16(dir_ + "/a.png", img);
  DepthImage back;
  ReadPng16(dir_ + "/a.png", &back);
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 11);
  EXPECT_EQ(back.data, img.data);
}

TEST_F(PngTest, RgbRoundTripAndDepthReaderRejectsColour) {
  RgbImage img;
  img.Resize(5, 4, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8>(i * 3);
  WritePngRgb(dir_ + "/b.png", img);
  RgbImage back;
  ReadPngRgb(dir_ + "/b.png", &back);
  EXPECT_EQ(back.data, img.data);
  DepthImage d;
  try {
    ReadPng16(dir_ + "/b.png", &d);
    FAIL() << "expected an error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("single-channel"), std::string::npos);
  }
}

TEST_F(PngTest, MissingAndNonPngFilesAreErrors) {
  DepthImage d;
  EXPECT_THROW(ReadPng16(dir_ + "/none.png", &d), Error);
  FILE *fp = fopen((dir_ + "/a.png").c_str(), "w");
  fputs("this is not a png file", fp);
  fclose(fp);
  EXPECT_THROW(ReadPng16(dir_ + "/a.png", &d), Error);
}

}  // namespace lipkit
