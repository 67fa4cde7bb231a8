// face/png-io-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "face/png-io.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <string>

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
    for (auto f : {"/a.png", "/b.png", "/cut.png", "/huge.png"})
      unlink((dir_ + f).c_str());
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

namespace {
void PutBe32(std::string *s, uint32 v) {
  for (int i = 3; i >= 0; --i) s->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
// One PNG chunk: length, type, data, CRC.
std::string Chunk(const std::string &type, const std::string &data) {
  std::string c;
  PutBe32(&c, static_cast<uint32>(data.size()));
  std::string td = type + data;
  c += td;
  PutBe32(&c, static_cast<uint32>(
                  crc32(0, reinterpret_cast<const Bytef *>(td.data()), td.size())));
  return c;
}
std::string ErrorReading(const std::string &path) {
  DepthImage d;
  try {
    ReadPng16(path, &d);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}
}  // namespace

// libpng's error (a longjmp) in the middle of the image: an Error naming
// the file, and nothing leaked (LeakSanitizer checks this in
// `make test-sanitize`; the row buffer used to be a std::vector that the
// longjmp skipped).
TEST_F(PngTest, TruncatedDepthMapIsAnErrorAndLeaksNothing) {
  DepthImage img;
  img.Resize(64, 48, 1);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = static_cast<uint16>((i * 2654435761u) >> 7);
  const std::string full = dir_ + "/a.png", cut = dir_ + "/cut.png";
  WritePng16(full, img);
  FILE *in = fopen(full.c_str(), "rb");
  ASSERT_NE(in, nullptr);
  std::string bytes(1 << 16, '\0');
  bytes.resize(fread(&bytes[0], 1, bytes.size(), in));
  fclose(in);
  ASSERT_GT(bytes.size(), 1000u);
  FILE *out = fopen(cut.c_str(), "wb");
  fwrite(bytes.data(), 1, bytes.size() / 2, out);
  fclose(out);
  for (int rep = 0; rep < 3; ++rep) {
    std::string e = ErrorReading(cut);
    EXPECT_NE(e.find("reading PNG " + cut), std::string::npos) << e;
  }
  DepthImage back;
  ReadPng16(full, &back);  // the reader is still usable
  EXPECT_EQ(back.data, img.data);
}

// A header claiming 100000 x 100000 pixels is refused by the shared read
// limit before anything is allocated.
TEST_F(PngTest, HugeHeaderIsRefusedBeforeAllocation) {
  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  PutBe32(&ihdr, 100000);
  PutBe32(&ihdr, 100000);
  ihdr += std::string("\x10\x00\x00\x00\x00", 5);  // 16-bit grey
  png += Chunk("IHDR", ihdr);
  png += Chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8));
  png += Chunk("IEND", "");
  const std::string path = dir_ + "/huge.png";
  FILE *out = fopen(path.c_str(), "wb");
  fwrite(png.data(), 1, png.size(), out);
  fclose(out);
  std::string e = ErrorReading(path);
  EXPECT_NE(e.find("Reading PNG " + path + " (width x height x channels): "
                   "impossible dimensions 100000 x 100000 x 1 ("),
            std::string::npos)
      << e;
}

}  // namespace lipkit
