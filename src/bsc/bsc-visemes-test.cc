// bsc/bsc-visemes-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-visemes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <iostream>
#include <random>

#include <Eigen/LU>
#include <Eigen/QR>

#include "base/log.h"

namespace lipkit {
namespace {

// Runs from the repository root (tests/run_unit.sh does).
const char *kTable = "conf/visemes_arkit.txt";

std::string ErrorOf(const std::string &text) {
  try {
    VisemeTable::Parse(text, "table.txt");
  } catch (const Error &e) {
    return e.what();
  }
  return "no error";
}

// A frame in the columns of `names` holding the mix sum_v x_v pose_v.
MatrixF MixFrame(const VisemeTable &t, const BscNames &names,
                 const VectorD &x) {
  VectorD f = t.Poses() * x;
  MatrixF frame = MatrixF::Zero(1, names.Dim());
  for (size_t k = 0; k < t.Shapes().size(); ++k)
    frame(0, names.IndexOrError(t.Shapes()[k], "test")) =
        static_cast<float>(f(k));
  return frame;
}

// min ||P x - f||^2 over x >= 0, sum(x) = 1, exactly: for every support S,
// the equality-constrained least-squares solution on S from its KKT system
// [P_S'P_S 1; 1' 0] [x; mu] = [P_S'f; 1]; the feasible one (x >= 0) with
// the least objective.
double ExhaustiveSimplexFit(const MatrixD &P, const VectorD &f,
                            VectorD *best_x) {
  const int n = static_cast<int>(P.cols());
  double best = std::numeric_limits<double>::infinity();
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::vector<int> cols;
    for (int j = 0; j < n; ++j)
      if (mask & (1 << j)) cols.push_back(j);
    const int k = static_cast<int>(cols.size());
    Eigen::MatrixXd ps(P.rows(), k);
    for (int c = 0; c < k; ++c) ps.col(c) = P.col(cols[c]);
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(k + 1, k + 1);
    kkt.topLeftCorner(k, k) = ps.transpose() * ps;
    kkt.topRightCorner(k, 1).setOnes();
    kkt.bottomLeftCorner(1, k).setOnes();
    Eigen::VectorXd rhs(k + 1);
    rhs.head(k) = ps.transpose() * f;
    rhs(k) = 1.0;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < k + 1) continue;
    Eigen::VectorXd sol = lu.solve(rhs);
    if (sol.head(k).minCoeff() < -1e-12) continue;
    VectorD x = VectorD::Zero(n);
    for (int c = 0; c < k; ++c) x(cols[c]) = std::max(0.0, sol(c));
    x /= x.sum();
    double obj = (P * x - f).squaredNorm();
    if (obj < best) {
      best = obj;
      *best_x = x;
    }
  }
  return best;
}

TEST(VisemeTable, ShippedTableIsTheOculusVisemesInOrder) {
  VisemeTable t = VisemeTable::Read(kTable);
  BscNames oculus = BscNames::Read("conf/viseme_names.txt");
  ASSERT_EQ(oculus.Dim(), 15);
  EXPECT_EQ(t.Names(), oculus);
  EXPECT_EQ(oculus.Name(0), "sil");
  EXPECT_EQ(oculus.Name(14), "U");
  // sil is the neutral face; every other viseme moves the face.
  EXPECT_EQ(t.Poses().col(0).cwiseAbs().maxCoeff(), 0.0);
  for (int v = 1; v < 15; ++v)
    EXPECT_GT(t.Poses().col(v).maxCoeff(), 0.0) << t.Names().Name(v);
  // The shapes are speech shapes: the network's 32 predictions cover them.
  BscNames speech = BscNames::Read("conf/bsc_names_speech32.txt");
  for (const std::string &s : t.Shapes()) EXPECT_GE(speech.Index(s), 0) << s;
  // Left and right shapes are symmetric.
  for (size_t k = 0; k < t.Shapes().size(); ++k) {
    const std::string &s = t.Shapes()[k];
    if (s.size() > 4 && s.compare(s.size() - 4, 4, "Left") == 0) {
      std::string r = s.substr(0, s.size() - 4) + "Right";
      auto it = std::find(t.Shapes().begin(), t.Shapes().end(), r);
      ASSERT_NE(it, t.Shapes().end()) << s;
      EXPECT_EQ(t.Poses().row(k), t.Poses().row(it - t.Shapes().begin())) << s;
    }
  }
  // No pose is a mix of the others, so each comes out alone.
  std::vector<std::string> mixes;
  EXPECT_TRUE(t.MixedVisemes(&mixes).empty())
      << (mixes.empty() ? "" : mixes[0]);
  // But the poses with the sum span 12 dimensions, not 15: mixes of several
  // visemes need not be unique (the header says so).
  MatrixD with_sum(t.Poses().rows() + 1, 15);
  with_sum.topRows(t.Poses().rows()) = t.Poses();
  with_sum.bottomRows(1).setOnes();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(with_sum);
  qr.setThreshold(1e-9);
  EXPECT_EQ(qr.rank(), 12);
}

TEST(VisemeTable, FindsPosesThatAreMixesOfOthers) {
  VisemeTable t = VisemeTable::Parse(
      "sil\nkk jawOpen=0.2\nTH jawOpen=0.1 mouthLowerDownLeft=0.2\n"
      "nn jawOpen=0.15 mouthLowerDownLeft=0.05\n"
      "aa jawOpen=0.4\n",  // twice kk: outside the mixes (sum <= 1)
      "t");
  std::vector<std::string> mixes;
  std::vector<std::string> mixed = t.MixedVisemes(&mixes);
  ASSERT_EQ(mixed.size(), 2u);
  // kk = 0.5 aa + 0.5 sil; nn = 0.25 TH + 0.625 kk + 0.125 sil (or with aa).
  EXPECT_EQ(mixed[0], "kk");
  EXPECT_EQ(mixed[1], "nn");
  EXPECT_NE(mixes[0].find("kk = "), std::string::npos) << mixes[0];
  EXPECT_NE(mixes[0].find("0.5 aa"), std::string::npos) << mixes[0];
}

TEST(VisemeTable, ParsesPosesInFileOrder) {
  VisemeTable t = VisemeTable::Parse(
      "# comment\nsil\n\naa jawOpen=0.5  # open\nO jawOpen=0.25\tmouthFunnel=1\n",
      "t.txt");
  ASSERT_EQ(t.NumVisemes(), 3);
  EXPECT_EQ(t.Names().Name(1), "aa");
  ASSERT_EQ(t.Shapes().size(), 2u);
  EXPECT_EQ(t.Shapes()[0], "jawOpen");
  EXPECT_EQ(t.Shapes()[1], "mouthFunnel");
  MatrixD want(2, 3);
  want << 0, 0.5, 0.25, 0, 0, 1;
  EXPECT_EQ(t.Poses(), want);
  EXPECT_TRUE(IsArkitShapeName("tongueOut"));
  EXPECT_TRUE(IsArkitShapeName("mouthLeft"));
  EXPECT_FALSE(IsArkitShapeName("JawOpen"));
  EXPECT_FALSE(IsArkitShapeName("headYaw"));
}

TEST(VisemeTable, ParseErrorsNameTheLineAndWhat) {
  std::string m = ErrorOf("sil\naa jawOpne=0.5\n");
  EXPECT_NE(m.find("table.txt:2"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown ARKit blendshape 'jawOpne'"), std::string::npos) << m;
  m = ErrorOf("aa JawOpen=0.5\n");
  EXPECT_NE(m.find("did you mean 'jawOpen'"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen=1.5\n");
  EXPECT_NE(m.find("must be in [0, 1], got 1.5"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen=-0.1\n");
  EXPECT_NE(m.find("must be in [0, 1]"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen=abc\n");
  EXPECT_NE(m.find("table.txt:1: weight of shape 'jawOpen' is not a finite number: 'abc'"),
            std::string::npos) << m;
  m = ErrorOf("aa jawOpen=nan\n");
  EXPECT_NE(m.find("not a finite number"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen\n");
  EXPECT_NE(m.find("expected <shape>=<weight>, got 'jawOpen'"), std::string::npos) << m;
  m = ErrorOf("aa =0.5\n");
  EXPECT_NE(m.find("expected <shape>=<weight>"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen=\n");
  EXPECT_NE(m.find("expected <shape>=<weight>"), std::string::npos) << m;
  m = ErrorOf("sil\naa jawOpen=0.5\n\naa jawOpen=0.6\n");
  EXPECT_NE(m.find("table.txt:4: viseme 'aa' is already on line 2"), std::string::npos) << m;
  m = ErrorOf("aa jawOpen=0.5 jawOpen=0.6\n");
  EXPECT_NE(m.find("shape 'jawOpen' given twice for viseme 'aa'"), std::string::npos) << m;
  m = ErrorOf("jawOpen=0.5\n");
  EXPECT_NE(m.find("expected a viseme name first"), std::string::npos) << m;
  m = ErrorOf("# nothing\n\n");
  EXPECT_NE(m.find("no viseme lines"), std::string::npos) << m;
  m = ErrorOf("a,a jawOpen=0.5\n");
  EXPECT_NE(m.find("invalid blendshape name 'a,a'"), std::string::npos) << m;
  EXPECT_THROW(VisemeTable::Read("/nonexistent/visemes.txt"), Error);
}

// Every shipped pose decomposes into its own viseme alone (within 1e-6);
// mixes of three visemes are recovered where the decomposition is unique
// (the mix avoids nn, the one pose that others span).
TEST(VisemeSolver, RecoversPosesAndMixes) {
  VisemeTable t = VisemeTable::Read(kTable);
  BscNames names = BscNames::Read("conf/bsc_names_51.txt");
  VisemeSolver solver(t, names, VisemeSolverOptions());
  EXPECT_EQ(solver.NumVisemes(), 15);
  EXPECT_EQ(solver.NumUsedShapes(), static_cast<int32>(t.Shapes().size()));
  EXPECT_TRUE(solver.MissingShapes().empty());
  EXPECT_EQ(solver.IgnoredShapes().size(), 51 - t.Shapes().size());
  VectorD w;
  for (int v = 0; v < 15; ++v) {
    VectorD x = VectorD::Zero(15);
    x(v) = 1;
    MatrixF f = MixFrame(t, names, x);
    double res = solver.SolveFrame(f.data(), &w);
    EXPECT_LT((w - x).cwiseAbs().maxCoeff(), 1e-6) << t.Names().Name(v);
    EXPECT_LT(res, 1e-6) << t.Names().Name(v);
  }
  // Each pose at any intensity: that viseme and sil.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> pick(1, 14);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    VectorD x = VectorD::Zero(15);
    const int v = pick(rng);
    x(v) = u(rng);
    x(0) = 1 - x(v);
    MatrixF f = MixFrame(t, names, x);
    double res = solver.SolveFrame(f.data(), &w);
    // The input is float: its rounding (1e-8 relative) passes through the
    // solve's conditioning.
    EXPECT_LT((w - x).cwiseAbs().maxCoeff(), 1e-5)
        << "trial " << trial << ": " << t.Names().Name(v) << " " << x(v);
    EXPECT_LT(res, 1e-6);
  }
  // Mixes of two or three: the face is rebuilt exactly (residual as small
  // as the true mix's), the weights are valid; they may be another of the
  // equally good decompositions.
  for (int trial = 0; trial < 200; ++trial) {
    VectorD x = VectorD::Zero(15);
    x(0) = trial % 2 ? u(rng) : 0.0;
    x(pick(rng)) += u(rng);
    x(pick(rng)) += u(rng);
    x /= x.sum();
    MatrixF f = MixFrame(t, names, x);
    double res = solver.SolveFrame(f.data(), &w);
    EXPECT_LT(res, 1e-6) << "trial " << trial;
    EXPECT_GE(w.minCoeff(), 0.0);
    EXPECT_NEAR(w.sum(), 1.0, 1e-12);
  }
}

TEST(VisemeSolver, NeutralAndHalfOpenFaces) {
  VisemeTable t = VisemeTable::Parse(
      "sil\naa jawOpen=0.6\nU mouthPucker=0.8 jawOpen=0.1\n", "t");
  BscNames names({"jawOpen", "mouthPucker", "eyeBlinkLeft"});
  VisemeSolver solver(t, names, VisemeSolverOptions());
  EXPECT_EQ(solver.IgnoredShapes(), std::vector<std::string>{"eyeBlinkLeft"});
  VectorD w;
  float neutral[3] = {0, 0, 1};  // a blink is not a viseme
  solver.SolveFrame(neutral, &w);
  EXPECT_NEAR(w(0), 1.0, 1e-12);
  EXPECT_EQ(w(1), 0.0);
  EXPECT_EQ(w(2), 0.0);
  float half[3] = {0.3f, 0, 0};
  solver.SolveFrame(half, &w);
  EXPECT_NEAR(w(0), 0.5, 1e-6);
  EXPECT_NEAR(w(1), 0.5, 1e-6);
  // Beyond the pose: the sum caps the viseme at 1 (the rest is residual).
  float wide[3] = {0.9f, 0, 0};
  double res = solver.SolveFrame(wide, &w);
  EXPECT_NEAR(w(1), 1.0, 1e-4);
  EXPECT_NEAR(res, 0.3, 1e-4);
  // Negative values (a regressor's undershoot) leave sil alone.
  float below[3] = {-0.2f, -0.1f, 0};
  solver.SolveFrame(below, &w);
  EXPECT_NEAR(w(0), 1.0, 1e-12);
}

// The weighted row against the exact simplex-constrained fit, on random
// poses and frames (brute force over supports): the weights agree within
// 5e-5 at the default --sum-weight=100 and within 1e-8 at 1e4 (measured:
// 7.8e-6 and 7.9e-10).
TEST(VisemeSolver, WeightedSumRowMatchesTheExactConstrainedFit) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst100 = 0, worst1e4 = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int V = 3 + trial % 5, S = 4 + trial % 4;
    std::string text = "sil\n";
    std::vector<std::string> shapes = {"jawOpen", "mouthClose", "mouthFunnel",
                                       "mouthPucker", "mouthSmileLeft",
                                       "mouthSmileRight", "mouthRollLower"};
    for (int v = 1; v < V; ++v) {
      text += "v" + std::to_string(v);
      for (int s = 0; s < S; ++s)
        if (u(rng) < 0.6) text += " " + shapes[s] + "=" + std::to_string(u(rng) * 0.8);
      text += "\n";
    }
    VisemeTable t = VisemeTable::Parse(text, "random");
    BscNames names(std::vector<std::string>(shapes.begin(), shapes.begin() + S));
    MatrixF frame(1, S);
    for (int s = 0; s < S; ++s) frame(0, s) = static_cast<float>(u(rng) * 0.7 - 0.1);
    VectorD f = VectorD::Zero(t.Shapes().size());
    for (size_t k = 0; k < t.Shapes().size(); ++k)
      f(k) = frame(0, names.Index(t.Shapes()[k]));
    VectorD exact;
    ExhaustiveSimplexFit(t.Poses(), f, &exact);
    for (double sw : {100.0, 1e4}) {
      VisemeSolverOptions opts;
      opts.sum_weight = sw;
      VisemeSolver solver(t, names, opts);
      VectorD w;
      solver.SolveFrame(frame.data(), &w);
      ASSERT_EQ(w.size(), exact.size());
      EXPECT_NEAR(w.sum(), 1.0, 1e-12);
      EXPECT_GE(w.minCoeff(), 0.0);
      double d = (w - exact).cwiseAbs().maxCoeff();
      double &worst = (sw == 100.0) ? worst100 : worst1e4;
      worst = std::max(worst, d);
    }
  }
  std::cout << "largest |w - exact|: " << worst100 << " (sum weight 100), "
            << worst1e4 << " (1e4)\n";
  EXPECT_LT(worst100, 5e-5);
  EXPECT_LT(worst1e4, 1e-8);
}

TEST(VisemeSolver, RidgeSharesBetweenIdenticalPoses) {
  VisemeTable t =
      VisemeTable::Parse("sil\nA jawOpen=0.5\nB jawOpen=0.5\n", "t");
  BscNames names({"jawOpen"});
  VisemeSolverOptions opts;
  opts.ridge = 0.01;
  VisemeSolver solver(t, names, opts);
  VectorD w;
  float f[1] = {0.4f};
  solver.SolveFrame(f, &w);
  EXPECT_NEAR(w(1), w(2), 1e-9);
  EXPECT_GT(w(1), 0.3);
  // Plain NNLS puts it all on one of them.
  VisemeSolver plain(t, names, VisemeSolverOptions());
  plain.SolveFrame(f, &w);
  EXPECT_NEAR(w(1) + w(2), 0.8, 1e-6);
  EXPECT_TRUE(w(1) == 0.0 || w(2) == 0.0);
}

TEST(VisemeSolver, MissingShapesCountAsZero) {
  VisemeTable t = VisemeTable::Parse(
      "sil\nPP mouthClose=0.5 mouthPressLeft=0.4\naa jawOpen=0.5\n", "t");
  BscNames names({"jawOpen", "mouthClose"});
  VisemeSolver solver(t, names, VisemeSolverOptions());
  EXPECT_EQ(solver.MissingShapes(), std::vector<std::string>{"mouthPressLeft"});
  EXPECT_EQ(solver.NumUsedShapes(), 2);
  VectorD w;
  float f[2] = {0.0f, 0.5f};
  solver.SolveFrame(f, &w);
  // With mouthPressLeft at 0, PP's pose fits the closed lips less than
  // fully: the least-squares weight is 0.5*0.5 / (0.5^2 + 0.4^2).
  EXPECT_NEAR(w(1), 0.25 / 0.41, 1e-3);
}

TEST(VisemeSolver, SolveChecksColumnsAndFiniteness) {
  VisemeTable t = VisemeTable::Parse("sil\naa jawOpen=0.5\n", "t");
  BscNames names({"jawOpen", "mouthClose"});
  VisemeSolver solver(t, names, VisemeSolverOptions());
  MatrixF in(3, 2), out;
  in << 0.1f, 0, 0.2f, 0, 0.3f, 0;
  double sq = 0;
  solver.Solve(in, &out, &sq);
  ASSERT_EQ(out.rows(), 3);
  ASSERT_EQ(out.cols(), 2);
  EXPECT_NEAR(out(2, 1), 0.6f, 1e-6);
  EXPECT_NEAR(sq, 0.0, 1e-10);
  in(1, 1) = std::numeric_limits<float>::quiet_NaN();
  try {
    solver.Solve(in, &out);
    FAIL() << "no error";
  } catch (const Error &e) {
    std::string m = e.what();
    EXPECT_NE(m.find("at frame 1, column 1 (mouthClose)"), std::string::npos) << m;
  }
  EXPECT_THROW(solver.Solve(MatrixF::Zero(2, 3), &out), Error);
  VisemeSolverOptions bad;
  bad.sum_weight = 0.5;
  EXPECT_THROW(bad.Validate(), Error);
  bad.sum_weight = 100;
  bad.ridge = -1;
  EXPECT_THROW(bad.Validate(), Error);
}

}  // namespace
}  // namespace lipkit
