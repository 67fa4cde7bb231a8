// matrix/compressed-matrix-test.cc -- compressed matrices against the bytes
// written by Kaldi's copy-feats --compress (tests/data/kaldi/formats).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/compressed-matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/log.h"
#include "matrix/archive-test-utils.h"
#include "matrix/kaldi-matrix.h"

namespace lipkit {
namespace {

const char kData[] = "tests/data/kaldi/";
const char kFormats[] = "tests/data/kaldi/formats/";

using test_utils::ParseArchive;
using test_utils::ReadFile;
using test_utils::WriteArchive;

// Compresses every matrix of a float archive with one method.
std::string CompressArchive(const std::string &float_ark_or_text,
                            CompressionMethod method) {
  auto mats = ParseArchive<MatrixHolder<float>>(float_ark_or_text);
  std::vector<std::pair<std::string, CompressedMatrix>> cms;
  for (const auto &kv : mats)
    cms.emplace_back(kv.first, CompressedMatrix(kv.second, method));
  return WriteArchive<CompressedMatrixHolder>(cms, true);
}

std::string Src() {
  return ReadFile(std::string(kData) + "inputs/float_matrix.src.txt");
}

TEST(CompressedMatrix, AllMethodsMatchKaldiBytes) {
  EXPECT_EQ(CompressArchive(Src(), kAutomaticMethod),
            ReadFile(std::string(kFormats) + "compressed_small.ark"));
  for (int method = 2; method <= 7; ++method) {
    SCOPED_TRACE(method);
    EXPECT_EQ(CompressArchive(Src(), CompressionMethodFromInt(method)),
              ReadFile(std::string(kFormats) + "compressed_method" +
                       std::to_string(method) + ".ark"));
  }
}

TEST(CompressedMatrix, DoubleInputMatchesKaldiBytes) {
  // Kaldi converts each element to float before coding, so a double copy
  // of the same values gives the same bytes.
  auto mats = ParseArchive<MatrixHolder<float>>(Src());
  for (int method = 1; method <= 7; ++method) {
    for (const auto &kv : mats) {
      std::ostringstream a, b;
      CompressedMatrix(kv.second, CompressionMethodFromInt(method))
          .Write(a, true);
      MatrixD d = kv.second.cast<double>();
      CompressedMatrix(d, CompressionMethodFromInt(method)).Write(b, true);
      EXPECT_EQ(a.str(), b.str()) << kv.first << " method " << method;
    }
  }
}

TEST(CompressedMatrix, SpeechFeaturesMatchKaldiBytes) {
  std::string fbank = ReadFile(std::string(kData) + "fbank40_hamming_10ms.ark");
  std::string got = CompressArchive(fbank, kAutomaticMethod);
  std::string want = ReadFile(std::string(kFormats) + "compressed_fbank40.ark");
  ASSERT_EQ(got.size(), want.size());
  size_t first_diff = 0;
  while (first_diff < got.size() && got[first_diff] == want[first_diff])
    ++first_diff;
  EXPECT_EQ(first_diff, got.size()) << "first differing byte";
}

TEST(CompressedMatrix, DecompressionMatchesKaldiText) {
  std::vector<std::string> names = {"compressed_small", "compressed_fbank40"};
  for (int m = 2; m <= 7; ++m)
    names.push_back("compressed_method" + std::to_string(m));
  for (const std::string &name : names) {
    SCOPED_TRACE(name);
    std::string ark = ReadFile(std::string(kFormats) + name + ".ark");
    // Through the matrix reader (token dispatch) ...
    auto mats = ParseArchive<MatrixHolder<float>>(ark);
    EXPECT_EQ(WriteArchive<MatrixHolder<float>>(mats, false),
              ReadFile(std::string(kFormats) + name + ".txt"));
    // ... and through the compressed holder, whose binary write must give
    // the input back unchanged and whose text write decompresses.
    auto cms = ParseArchive<CompressedMatrixHolder>(ark);
    EXPECT_EQ(WriteArchive<CompressedMatrixHolder>(cms, true), ark);
    EXPECT_EQ(WriteArchive<CompressedMatrixHolder>(cms, false),
              ReadFile(std::string(kFormats) + name + ".txt"));
    // Double decompression equals float decompression widened.
    auto dmats = ParseArchive<MatrixHolder<double>>(ark);
    for (size_t i = 0; i < mats.size(); ++i)
      EXPECT_TRUE(dmats[i].second == mats[i].second.cast<double>());
  }
}

TEST(CompressedMatrix, EmptyMatrixAsKaldi) {
  std::string want =
      ReadFile(std::string(kFormats) + "empty_matrix_compressed.ark");
  EXPECT_EQ(CompressArchive(
                ReadFile(std::string(kData) + "inputs/empty_matrix.src.txt"),
                kAutomaticMethod),
            want);
  auto cms = ParseArchive<CompressedMatrixHolder>(want);
  ASSERT_EQ(cms.size(), 1u);
  EXPECT_TRUE(cms[0].second.Empty());
  EXPECT_EQ(cms[0].second.NumRows(), 0);
  auto mats = ParseArchive<MatrixHolder<float>>(want);
  ASSERT_EQ(mats.size(), 1u);
  EXPECT_EQ(mats[0].second.size(), 0);
  // An empty entry followed by another entry still parses.
  std::string two = want + ReadFile(std::string(kFormats) +
                                    "compressed_small.ark");
  EXPECT_EQ(ParseArchive<MatrixHolder<float>>(two).size(), 3u);
}

TEST(CompressedMatrix, RejectsNanAndInf) {
  MatrixF m = MatrixF::Zero(3, 3);
  m(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(CompressedMatrix(m, kAutomaticMethod), Error);
  m(1, 2) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(CompressedMatrix(m, kSpeechFeature), Error);
  MatrixD d = MatrixD::Zero(2, 2);
  d(0, 0) = 1e300;  // does not fit a float
  EXPECT_THROW(CompressedMatrix(d, kTwoByteAuto), Error);
  EXPECT_THROW(CompressionMethodFromInt(0), Error);
  EXPECT_THROW(CompressionMethodFromInt(8), Error);
}

// Error bounds of each format on random data (seeded).
TEST(CompressedMatrix, ErrorWithinQuantizationStep) {
  std::mt19937 rng(5);
  std::normal_distribution<float> g(3.0f, 4.0f);
  MatrixF m(200, 13);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = g(rng);
  float lo = *std::min_element(m.data(), m.data() + m.size());
  float hi = *std::max_element(m.data(), m.data() + m.size());
  struct Case {
    CompressionMethod method;
    double max_err;  // bound on |decompressed - original|
  };
  // CM2: half a step of (hi-lo)/65535 plus float rounding; CM3: half of
  // (hi-lo)/255; CM: the widest byte interval is a quarter of the column
  // range over 64 codes, so the error is below range/256 + the header step.
  const double range = hi - lo;
  for (Case c : {Case{kTwoByteAuto, range / 65535 * 0.51 + 1e-5},
                 Case{kOneByteAuto, range / 255 * 0.51 + 1e-5},
                 Case{kSpeechFeature, range / 128}}) {
    CompressedMatrix cm(m, c.method);
    MatrixF back;
    cm.CopyToMat(&back);
    ASSERT_EQ(back.rows(), m.rows());
    double err = 0;
    for (Eigen::Index i = 0; i < m.size(); ++i)
      err = std::max(err, std::abs(static_cast<double>(back.data()[i]) -
                                   m.data()[i]));
    EXPECT_LT(err, c.max_err) << "method " << c.method;
  }
  // Integer methods are exact on integers in their range.
  MatrixF ints(3, 4);
  ints << 0, 1, 2, 255, 17, 100, 254, 3, 9, 8, 7, 6;
  MatrixF back;
  CompressedMatrix(ints, kOneByteUnsignedInteger).CopyToMat(&back);
  EXPECT_TRUE(back == ints);
  ints(0, 0) = -32768;
  ints(0, 1) = 32767;
  CompressedMatrix(ints, kTwoByteSignedInteger).CopyToMat(&back);
  EXPECT_LT((back - ints).cwiseAbs().sum(), 0.1);
}

TEST(CompressedMatrix, ConstantAndShortColumns) {
  // Constant matrices and columns of 1..5 rows exercise the header
  // adjustments that keep percentiles strictly increasing.
  for (int rows = 1; rows <= 6; ++rows) {
    MatrixF m = MatrixF::Constant(rows, 3, -2.5f);
    for (int method = 1; method <= 7; ++method) {
      CompressedMatrix cm(m, CompressionMethodFromInt(method));
      MatrixF back;
      cm.CopyToMat(&back);
      ASSERT_EQ(back.rows(), rows);
      EXPECT_TRUE(back.allFinite());
      std::stringstream ss;
      cm.Write(ss, true);
      CompressedMatrix again;
      again.Read(ss, true);
      std::ostringstream a, b;
      cm.Write(a, true);
      again.Write(b, true);
      EXPECT_EQ(a.str(), b.str());
    }
  }
}

TEST(CompressedMatrix, TextReadCompresses) {
  std::istringstream is(" [\n  1 2 \n  3 4 ]\n");
  CompressedMatrix cm;
  cm.Read(is, false);
  EXPECT_EQ(cm.Format(), "CM2");
  EXPECT_EQ(cm.NumRows(), 2);
  EXPECT_EQ(cm.NumCols(), 2);
}

// Every strict prefix of a compressed archive must throw, or (cut between
// entries) give the leading entries.
TEST(CompressedMatrix, EveryTruncationThrows) {
  for (const char *f : {"compressed_small.ark", "compressed_method2.ark",
                        "compressed_method5.ark", "empty_matrix_compressed.ark"}) {
    SCOPED_TRACE(f);
    std::string bytes = ReadFile(std::string(kFormats) + f);
    size_t full = ParseArchive<CompressedMatrixHolder>(bytes).size();
    for (size_t len = 0; len < bytes.size(); ++len) {
      std::string prefix = bytes.substr(0, len);
      for (int holder = 0; holder < 2; ++holder) {
        try {
          size_t n;
          std::string again;
          if (holder == 0) {
            auto part = ParseArchive<CompressedMatrixHolder>(prefix);
            n = part.size();
            again = WriteArchive<CompressedMatrixHolder>(part, true);
          } else {
            auto part = ParseArchive<MatrixHolder<float>>(prefix);
            n = part.size();
            again = bytes.substr(0, len);  // checked through holder 0
          }
          // The empty matrix's last 4 zero bytes are optional (Kaldi's own
          // reader does not read them).
          if (std::string(f) == "empty_matrix_compressed.ark" && len >= 29)
            continue;
          EXPECT_LT(n, full) << "prefix " << len;
          EXPECT_EQ(again, prefix) << "accepted a cut inside an entry at "
                                   << len;
        } catch (const Error &) {
        }
      }
    }
  }
}

// Corrupting bytes of valid archives (seeded) must give lipkit::Error or a
// parse, never a crash or another exception.
TEST(CompressedMatrix, CorruptedArchivesFailCleanly) {
  std::mt19937 rng(23);
  for (const char *f : {"compressed_small.ark", "compressed_method2.ark",
                        "compressed_method5.ark", "float_matrix.ark",
                        "double_matrix.ark", "float_vector.ark"}) {
    SCOPED_TRACE(f);
    const std::string bytes = ReadFile(std::string(kFormats) + f);
    int parsed = 0, failed = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      std::string b = bytes;
      int n = 1 + rng() % 3;
      for (int i = 0; i < n; ++i)
        b[rng() % b.size()] = static_cast<char>(rng() % 256);
      try {
        if (std::string(f) == "float_vector.ark")
          ParseArchive<VectorHolder<float>>(b);
        else if (std::string(f).compare(0, 10, "compressed") == 0)
          ParseArchive<CompressedMatrixHolder>(b);
        else
          ParseArchive<MatrixHolder<double>>(b);
        ++parsed;
      } catch (const Error &) {
        ++failed;
      }
    }
    EXPECT_GT(failed, 0);
    EXPECT_GT(parsed, 0);
  }
}

TEST(CompressedMatrix, BadInput) {
  auto err = [](const std::string &bytes) -> std::string {
    std::istringstream is(bytes);
    MatrixF m;
    try {
      ReadKaldiMatrix(is, true, &m);
    } catch (const Error &e) {
      return e.what();
    }
    return "";
  };
  auto header = [](float mn, float rg, int32 r, int32 c) {
    std::string s;
    s.append(reinterpret_cast<const char *>(&mn), 4);
    s.append(reinterpret_cast<const char *>(&rg), 4);
    s.append(reinterpret_cast<const char *>(&r), 4);
    s.append(reinterpret_cast<const char *>(&c), 4);
    return s;
  };
  std::string e = err("CM4 " + header(0, 1, 2, 2));
  EXPECT_NE(e.find("expected token FM, DM, CM, CM2 or CM3"), std::string::npos)
      << e;
  e = err("CM2 " + header(0, 1, -3, 40));
  EXPECT_NE(e.find("impossible dimensions -3 x 40"), std::string::npos) << e;
  e = err("CM2 " + header(0, 1, 0, 40));
  EXPECT_NE(e.find("impossible dimensions 0 x 40"), std::string::npos) << e;
  e = err("CM " + header(0, 1, 100000, 100000));
  EXPECT_NE(e.find("impossible dimensions"), std::string::npos) << e;
  e = err("CM3 " + header(0, 1, 3, 4) + std::string(5, 'x'));
  EXPECT_NE(e.find("truncated: expected 12 bytes of data, got 5"),
            std::string::npos)
      << e;
}

}  // namespace
}  // namespace lipkit
