// bsc/mann-whitney-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/mann-whitney.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "base/log.h"

namespace lipkit {
namespace {

const char *kDir = "tests/data/mann-whitney/";  // run from the repository root

// Every case of tests/data/mann-whitney/expected.txt (scipy 1.10.1's
// mannwhitneyu, see make_expected.py there): U1 exactly, the p-value within
// 1e-6 absolute and 1e-6 relative (the tiny p-values of well-separated
// samples are checked relatively).
TEST(MannWhitney, MatchesScipyReference) {
  std::ifstream is(std::string(kDir) + "expected.txt");
  ASSERT_TRUE(is.good()) << "missing " << kDir << "expected.txt";
  std::string line;
  int num_cases = 0, num_exact = 0;
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, cont;
    MannWhitneyOptions opts;
    double u1, p;
    ASSERT_TRUE(ls >> name >> opts.alternative >> opts.method >> cont >> u1 >>
                p)
        << line;
    opts.use_continuity = (cont == "true");
    std::vector<double> x = ReadSample(std::string(kDir) + name + ".x", 0);
    std::vector<double> y = ReadSample(std::string(kDir) + name + ".y", 0);
    MannWhitneyResult r = MannWhitneyU(x, y, opts);
    EXPECT_EQ(r.u1, u1) << line;
    EXPECT_NEAR(r.p_value, p, 1e-6) << line;
    EXPECT_NEAR(r.p_value, p, 1e-6 * p) << line;
    EXPECT_EQ(r.u1 + r.u2, static_cast<double>(r.n1 * r.n2));
    ++num_cases;
    if (r.exact) ++num_exact;
  }
  EXPECT_GE(num_cases, 40);
  EXPECT_GE(num_exact, 15);  // both methods are exercised
}

TEST(MannWhitney, AutoChoosesMethodLikeScipy) {
  MannWhitneyOptions opts;
  std::vector<double> a = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<double> b = {1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5};
  EXPECT_TRUE(MannWhitneyU(a, b, opts).exact);  // one sample has 8
  b.push_back(9.5);
  EXPECT_FALSE(MannWhitneyU(a, b, opts).exact);  // both have 9
  std::vector<double> c = {1, 2, 2};
  EXPECT_FALSE(MannWhitneyU(c, {3, 4}, opts).exact);  // ties
  EXPECT_TRUE(MannWhitneyU(c, {3, 4}, opts).has_ties);
}

// The exact null distribution against a brute-force enumeration of every
// way of splitting ranks 0..m+n-1 into the two samples.
TEST(MannWhitney, ExactSfMatchesEnumeration) {
  for (int m = 1; m <= 5; ++m) {
    for (int n = 1; n <= 6; ++n) {
      int total = m + n;
      std::vector<int> hist(m * n + 1, 0);
      int subsets = 0;
      for (int mask = 0; mask < (1 << total); ++mask) {
        if (__builtin_popcount(mask) != m) continue;
        ++subsets;
        int u = 0, ys = 0;
        for (int r = 0; r < total; ++r) {
          if (mask & (1 << r))
            u += ys;
          else
            ++ys;
        }
        ++hist[u];
      }
      int above = 0;
      for (int k = m * n; k >= 0; --k) {
        above += hist[k];
        EXPECT_NEAR(MannWhitneyExactSf(k, m, n),
                    static_cast<double>(above) / subsets, 1e-14)
            << "m=" << m << " n=" << n << " k=" << k;
      }
      EXPECT_EQ(MannWhitneyExactSf(m * n + 1, m, n), 0.0);
    }
  }
}

TEST(MannWhitney, BadInputIsAnError) {
  MannWhitneyOptions opts;
  EXPECT_THROW(MannWhitneyU({}, {1.0}, opts), Error);
  EXPECT_THROW(MannWhitneyU({NAN}, {1.0}, opts), Error);
  EXPECT_THROW(MannWhitneyExactSf(10, 1000, 1000), Error);  // too large
  opts.alternative = "both";
  EXPECT_THROW(MannWhitneyU({1.0}, {2.0}, opts), Error);
  opts.alternative = "two-sided";
  opts.method = "permutation";
  EXPECT_THROW(MannWhitneyU({1.0}, {2.0}, opts), Error);
}

TEST(MannWhitney, ReadSampleColumnsAndErrors) {
  std::string path = ::testing::TempDir() + "/mw-sample.txt";
  {
    std::ofstream os(path);
    os << "# score_a score_b\n1 2\n3 NA\n5 6 # note\n";
  }
  EXPECT_EQ(ReadSample(path, 1), (std::vector<double>{1, 3, 5}));
  EXPECT_EQ(ReadSample(path, 2), (std::vector<double>{2, 6}));
  EXPECT_THROW(ReadSample(path, 3), Error);
  EXPECT_THROW(ReadSample(path, 0), Error);  // "NA" is not a number there
  {
    std::ofstream os(path);
    os << "1\n2\nnan\n";
  }
  try {
    ReadSample(path, 0);
    FAIL() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("mw-sample.txt:3"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lipkit
