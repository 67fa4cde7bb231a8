// matrix/kaldi-matrix-test.cc -- Kaldi matrix/vector encodings against the
// outputs of the real Kaldi toolkit in tests/data/kaldi/formats.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "matrix/kaldi-matrix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/log.h"
#include "matrix/archive-test-utils.h"

namespace lipkit {
namespace {

const char kFormats[] = "tests/data/kaldi/formats/";
const char kInputs[] = "tests/data/kaldi/inputs/";

using test_utils::ParseArchive;
using test_utils::ReadFile;
using test_utils::WriteArchive;

// Every strict prefix of a valid archive must either throw or, when cut
// exactly between two entries, give the leading entries unchanged.
template <class Holder>
void CheckAllTruncations(const std::string &bytes) {
  auto full = ParseArchive<Holder>(bytes);
  for (size_t len = 0; len < bytes.size(); ++len) {
    std::string prefix = bytes.substr(0, len);
    try {
      auto part = ParseArchive<Holder>(prefix);
      bool binary = bytes.find(std::string("\0B", 2)) != std::string::npos;
      // Text may lack only its final newline.
      if (!binary && prefix + "\n" == bytes) continue;
      ASSERT_LT(part.size(), full.size()) << "prefix length " << len;
      for (size_t i = 0; i < part.size(); ++i) {
        EXPECT_EQ(part[i].first, full[i].first);
        EXPECT_TRUE(part[i].second == full[i].second) << "prefix " << len;
      }
      // A clean cut means the written prefix reproduces these bytes (text
      // may lack only the final newline).
      std::string again = WriteArchive<Holder>(part, binary);
      bool clean = again == prefix || (!binary && again == prefix + "\n");
      EXPECT_TRUE(clean) << "accepted a cut inside an entry at " << len;
    } catch (const Error &) {
      // expected
    }
  }
}

TEST(KaldiMatrix, FloatArchiveMatchesKaldiBytes) {
  std::string ark = ReadFile(std::string(kFormats) + "float_matrix.ark");
  auto items = ParseArchive<MatrixHolder<float>>(ark);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].first, "mat_a");
  ASSERT_EQ(items[0].second.rows(), 3);
  ASSERT_EQ(items[0].second.cols(), 4);
  EXPECT_EQ(items[0].second(1, 3), 100.0f);
  EXPECT_EQ(items[0].second(2, 3), -3e-07f);
  EXPECT_TRUE(std::signbit(items[0].second(2, 1)));  // "-0"
  EXPECT_EQ(items[1].second(1, 1), 1e10f);
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(items, true), ark);
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(items, false),
            ReadFile(std::string(kFormats) + "float_matrix.txt"));
}

TEST(KaldiMatrix, TextSourceParsesToKaldiBinary) {
  // The hand-written source has a row on the '[' line, "-3.0e-7", "1e10"
  // and rows without a trailing space.
  auto items = ParseArchive<MatrixHolder<float>>(
      ReadFile(std::string(kInputs) + "float_matrix.src.txt"));
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(items, true),
            ReadFile(std::string(kFormats) + "float_matrix.ark"));
  auto empty = ParseArchive<MatrixHolder<float>>(
      ReadFile(std::string(kInputs) + "empty_matrix.src.txt"));
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(empty, true),
            ReadFile(std::string(kFormats) + "empty_matrix.ark"));
}

TEST(KaldiMatrix, DoubleArchiveAndConversionToFloat) {
  std::string ark = ReadFile(std::string(kFormats) + "double_matrix.ark");
  auto d = ParseArchive<MatrixHolder<double>>(ark);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(WriteArchive<MatrixHolder<double>>(d, true), ark);
  EXPECT_EQ(WriteArchive<MatrixHolder<double>>(d, false),
            ReadFile(std::string(kFormats) + "double_matrix.txt"));
  auto f = ParseArchive<MatrixHolder<float>>(ark);  // DM read as float
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(f, true),
            ReadFile(std::string(kFormats) + "double_matrix_as_float.ark"));
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(f, false),
            ReadFile(std::string(kFormats) + "double_matrix_as_float.txt"));
  // And FM read as double converts back exactly.
  auto back = ParseArchive<MatrixHolder<double>>(
      ReadFile(std::string(kFormats) + "double_matrix_as_float.ark"));
  for (size_t i = 0; i < back.size(); ++i)
    EXPECT_TRUE(back[i].second == f[i].second.cast<double>());
}

TEST(KaldiMatrix, SingleMatrixFile) {
  std::string bin = ReadFile(std::string(kFormats) + "float_matrix_single.bin");
  std::istringstream is(bin);
  MatrixHolder<float> h;
  h.Read(is);
  EXPECT_EQ(is.peek(), EOF);
  std::ostringstream ob, ot;
  MatrixHolder<float>::Write(ob, true, h.Value());
  MatrixHolder<float>::Write(ot, false, h.Value());
  EXPECT_EQ(ob.str(), bin);
  EXPECT_EQ(ot.str(),
            ReadFile(std::string(kFormats) + "float_matrix_single.txt"));
  std::istringstream src(
      ReadFile(std::string(kInputs) + "float_matrix_single.src.txt"));
  MatrixHolder<float> h2;
  h2.Read(src);
  EXPECT_TRUE(h2.Value() == h.Value());
}

TEST(KaldiMatrix, EmptyMatrix) {
  std::string ark = ReadFile(std::string(kFormats) + "empty_matrix.ark");
  auto items = ParseArchive<MatrixHolder<float>>(ark);
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].second.size(), 0);
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(items, true), ark);
  EXPECT_EQ(WriteArchive<MatrixHolder<float>>(items, false),
            ReadFile(std::string(kFormats) + "empty_matrix.txt"));
  // A 0 x 5 matrix is written as Kaldi's 0 x 0.
  std::ostringstream os;
  WriteKaldiMatrix(os, false, MatrixF(0, 5));
  EXPECT_EQ(os.str(), " [ ]\n");
}

TEST(KaldiVector, FloatArchiveMatchesKaldiBytes) {
  std::string ark = ReadFile(std::string(kFormats) + "float_vector.ark");
  auto items = ParseArchive<VectorHolder<float>>(ark);
  ASSERT_EQ(items.size(), 3u);
  EXPECT_EQ(items[0].second.size(), 3);
  EXPECT_EQ(items[0].second[2], 3e-05f);
  EXPECT_EQ(items[2].second.size(), 0);
  EXPECT_EQ(WriteArchive<VectorHolder<float>>(items, true), ark);
  EXPECT_EQ(WriteArchive<VectorHolder<float>>(items, false),
            ReadFile(std::string(kFormats) + "float_vector.txt"));
  auto src = ParseArchive<VectorHolder<float>>(
      ReadFile(std::string(kInputs) + "float_vector.src.txt"));
  EXPECT_EQ(WriteArchive<VectorHolder<float>>(src, true), ark);
  // FV read as double, written as DV, read back as float: unchanged.
  auto d = ParseArchive<VectorHolder<double>>(ark);
  auto f = ParseArchive<VectorHolder<float>>(
      WriteArchive<VectorHolder<double>>(d, true));
  EXPECT_EQ(WriteArchive<VectorHolder<float>>(f, true), ark);
}

template <typename Real>
Matrix<Real> RandomMatrix(std::mt19937 *rng, int rows, int cols) {
  std::normal_distribution<double> g(0.0, 10.0);
  Matrix<Real> m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = static_cast<Real>(g(*rng));
  return m;
}

template <typename Real>
void RoundTrip() {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 20; ++trial) {
    int rows = trial == 0 ? 0 : 1 + rng() % 30, cols = 1 + rng() % 13;
    Matrix<Real> m = RandomMatrix<Real>(&rng, rows, cols);
    if (rows == 0) m.resize(0, 0);
    for (bool binary : {true, false}) {
      std::stringstream ss;
      MatrixHolder<Real>::Write(ss, binary, m);
      MatrixHolder<Real> h;
      h.Read(ss);
      ASSERT_EQ(h.Value().rows(), m.rows());
      ASSERT_EQ(h.Value().cols(), m.cols());
      if (binary) {
        EXPECT_TRUE(h.Value() == m);
      } else if (m.size() > 0) {
        // 7 significant digits in text: relative error below 1e-6.
        double err = 0;
        for (Eigen::Index i = 0; i < m.size(); ++i)
          err = std::max(err, std::abs(static_cast<double>(h.Value().data()[i]) -
                                       m.data()[i]) /
                                  std::abs(static_cast<double>(m.data()[i])));
        EXPECT_LT(err, 1e-6);
      }
      EXPECT_EQ(ss.peek(), EOF);
    }
    Vector<Real> v = RandomMatrix<Real>(&rng, cols, 1);
    std::stringstream ss;
    VectorHolder<Real>::Write(ss, true, v);
    VectorHolder<Real> vh;
    vh.Read(ss);
    EXPECT_TRUE(vh.Value() == v);
  }
}

TEST(KaldiMatrix, RoundTripFloat) { RoundTrip<float>(); }
TEST(KaldiMatrix, RoundTripDouble) { RoundTrip<double>(); }

std::string ErrorOf(const std::string &text, bool binary) {
  std::istringstream is(text);
  MatrixF m;
  try {
    ReadKaldiMatrix(is, binary, &m);
  } catch (const Error &e) {
    return e.what();
  }
  return "";
}

TEST(KaldiMatrix, TextInfNan) {
  std::istringstream is(" [ inf -inf nan \n  1 -nan 3 ]\n");
  MatrixF m;
  ReadKaldiMatrix(is, false, &m);
  ASSERT_EQ(m.rows(), 2);
  EXPECT_TRUE(std::isinf(m(0, 0)) && m(0, 0) > 0);
  EXPECT_TRUE(std::isinf(m(0, 1)) && m(0, 1) < 0);
  EXPECT_TRUE(std::isnan(m(0, 2)));
  EXPECT_TRUE(std::isnan(m(1, 1)));
  std::ostringstream os;
  os.precision(7);
  MatrixF row = m.topRows(1);
  WriteKaldiMatrix(os, false, row);
  EXPECT_EQ(os.str(), " [\n  inf -inf nan ]\n");
}

TEST(KaldiMatrix, TextErrors) {
  EXPECT_NE(ErrorOf(" [\n 1 2 3\n 4 5 ]\n", false).find("unequal length"),
            std::string::npos);
  std::string e = ErrorOf(" [\n 1 2 3\n 4 5 6\n", false);
  EXPECT_NE(e.find("expected ']'"), std::string::npos) << e;
  EXPECT_NE(e.find("end of file"), std::string::npos) << e;
  EXPECT_NE(ErrorOf(" 1 2 ]\n", false).find("expected '['"),
            std::string::npos);
  EXPECT_NE(ErrorOf(" [ 1 x2 ]\n", false).find("'x2'"), std::string::npos);
  EXPECT_NE(ErrorOf(" [ 1 1e99999 ]\n", false).find("1e99999"),
            std::string::npos);
  std::istringstream vs(" [ 1 2 ");
  VectorF v;
  EXPECT_THROW(ReadKaldiVector(vs, false, &v), Error);
}

std::string Int32(int32 v) {
  std::string s(1, '\4');
  s.append(reinterpret_cast<const char *>(&v), 4);
  return s;
}

TEST(KaldiMatrix, BinaryErrors) {
  std::string e = ErrorOf("XM " + Int32(1) + Int32(1), true);
  EXPECT_NE(e.find("expected token FM, DM"), std::string::npos) << e;
  e = ErrorOf("FM " + Int32(-3) + Int32(40), true);
  EXPECT_NE(e.find("impossible dimensions -3 x 40"), std::string::npos) << e;
  e = ErrorOf("FM " + Int32(1 << 20) + Int32(1 << 20), true);
  EXPECT_NE(e.find("impossible dimensions"), std::string::npos) << e;
  std::string data(4 * 4 * 17 + 8, 'a');  // 17 rows and a half
  e = ErrorOf("FM " + Int32(40) + Int32(4) + data, true);
  EXPECT_NE(e.find("truncated: expected 40x4 floats, got end of file after "
                   "row 17"),
            std::string::npos)
      << e;
  e = ErrorOf("FM " + std::string("\4\1\0", 3), true);
  EXPECT_NE(e.find("number of rows"), std::string::npos) << e;
  e = ErrorOf("FM " + std::string("\x08", 1) + Int32(2), true);
  EXPECT_FALSE(e.empty());
  auto verr = [](const std::string &bytes) -> std::string {
    std::istringstream is(bytes);
    VectorD v;
    try {
      ReadKaldiVector(is, true, &v);
    } catch (const Error &e) {
      return e.what();
    }
    return "";
  };
  e = verr("DV " + Int32(-2));
  EXPECT_NE(e.find("impossible dimension -2"), std::string::npos) << e;
  e = verr("DV " + Int32(3) + std::string(12, 'a'));
  EXPECT_NE(e.find("truncated: expected 3 doubles, got end of file after 1"),
            std::string::npos)
      << e;
  e = verr("FM " + Int32(3));
  EXPECT_NE(e.find("expected token FV or DV, got 'FM'"), std::string::npos)
      << e;
}

TEST(KaldiMatrix, EveryTruncationThrows) {
  for (const char *f : {"double_matrix.ark", "double_matrix.txt"}) {
    SCOPED_TRACE(f);
    CheckAllTruncations<MatrixHolder<double>>(
        ReadFile(std::string(kFormats) + f));
  }
  for (const char *f : {"float_matrix.ark", "empty_matrix.ark",
                        "float_matrix.txt", "float_matrix_single.txt"}) {
    SCOPED_TRACE(f);
    CheckAllTruncations<MatrixHolder<float>>(
        ReadFile(std::string(kFormats) + f));
  }
  for (const char *f : {"float_vector.ark", "float_vector.txt"}) {
    SCOPED_TRACE(f);
    CheckAllTruncations<VectorHolder<float>>(
        ReadFile(std::string(kFormats) + f));
  }
}

TEST(MatrixRange, ParsesKaldiRanges) {
  int32 ro, rc, co, cc;
  ParseMatrixRange("[1:2]", 5, 4, &ro, &rc, &co, &cc);
  EXPECT_EQ(ro, 1); EXPECT_EQ(rc, 2); EXPECT_EQ(co, 0); EXPECT_EQ(cc, 4);
  ParseMatrixRange("0:4,1:3", 5, 4, &ro, &rc, &co, &cc);
  EXPECT_EQ(ro, 0); EXPECT_EQ(rc, 5); EXPECT_EQ(co, 1); EXPECT_EQ(cc, 3);
  ParseMatrixRange("[:,2:3]", 5, 4, &ro, &rc, &co, &cc);
  EXPECT_EQ(ro, 0); EXPECT_EQ(rc, 5); EXPECT_EQ(co, 2); EXPECT_EQ(cc, 2);
  ParseMatrixRange("[3:,:1]", 5, 4, &ro, &rc, &co, &cc);
  EXPECT_EQ(ro, 3); EXPECT_EQ(rc, 2); EXPECT_EQ(co, 0); EXPECT_EQ(cc, 2);
  // Kaldi tolerates a last row up to rows + 2 (segment rounding), clipped.
  ParseMatrixRange("[2:6]", 5, 4, &ro, &rc, &co, &cc);
  EXPECT_EQ(ro, 2); EXPECT_EQ(rc, 3);
  for (const char *bad : {"[0:8]", "[3:2]", "[-1:2]", "[0:1,0:4]", "[x:2]",
                          "[]", "[1:2,]", "[1:2,3:4,5:6]", "[5:5]", "[1]"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(ParseMatrixRange(bad, 5, 4, &ro, &rc, &co, &cc), Error);
  }
  try {
    ParseMatrixRange("[0:9]", 5, 4, &ro, &rc, &co, &cc);
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("with 5 rows"), std::string::npos)
        << e.what();
  }
}

TEST(MatrixRange, ExtractRange) {
  MatrixF m(4, 3);
  for (int i = 0; i < 12; ++i) m.data()[i] = static_cast<float>(i);
  MatrixF out;
  EXPECT_TRUE(MatrixHolder<float>::ExtractRange(m, "[1:2,1:2]", &out));
  MatrixF want(2, 2);
  want << 4, 5, 7, 8;
  EXPECT_TRUE(out == want);
  EXPECT_THROW(MatrixHolder<float>::ExtractRange(m, "[0:1,0:3]", &out), Error);
}

}  // namespace
}  // namespace lipkit
