// seq/smbr-train-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/smbr-train.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hmm/hmm-topology.h"

namespace lipkit {
namespace {

TransitionModel MonophoneModel() {
  HmmTopology topo = MakeStandardTopology({2, 3}, {1});
  std::vector<TransitionModel::Tuple> tuples;
  int32 pdf = 0;
  for (int32 phone = 1; phone <= 3; phone++)
    for (int32 s = 0; s < topo.NumPdfClasses(phone); s++)
      tuples.push_back({phone, s, pdf++});
  return TransitionModel(topo, tuples);
}

MatrixF Softmax(const MatrixF &z) {
  MatrixF y(z.rows(), z.cols());
  for (int32 t = 0; t < z.rows(); t++) {
    const double m = z.row(t).maxCoeff();
    double sum = 0.0;
    for (int32 k = 0; k < z.cols(); k++) sum += std::exp(z(t, k) - m);
    for (int32 k = 0; k < z.cols(); k++)
      y(t, k) = std::exp(z(t, k) - m) / sum;
  }
  return y;
}

// The derivative handed to Backprop is d(-F)/d(logits), through the
// softmax and the prior: compared with central differences of F.
TEST(SmbrTrain, LogitDerivativeEqualsFiniteDifferences) {
  const TransitionModel tm = MonophoneModel();
  PhoneLm lm;
  PhoneLmOptions lm_opts;
  lm_opts.order = 2;
  lm.Estimate({{1, 2, 3, 1}, {1, 3, 2, 1}, {1, 2, 1}}, lm_opts);
  DenGraph graph;
  BuildDenGraph(tm, lm, DenGraphOptions(), &graph);
  VectorD counts(tm.NumPdfs());
  for (int32 p = 0; p < counts.size(); p++) counts(p) = 10 + 3 * p;
  const PdfPrior prior(counts);
  const int32 T = 14, P = tm.NumPdfs();
  std::mt19937 rng(4);
  std::normal_distribution<float> gauss(0.0f, 3.0f);
  MatrixF z(T, P);
  for (int32 t = 0; t < T; t++)
    for (int32 k = 0; k < P; k++) z(t, k) = gauss(rng);
  std::vector<int32> ref(T);
  for (int32 t = 0; t < T; t++) ref[t] = t < 5 ? t : 5 + (t % 6);
  const double scale = 0.5;
  SmbrResult r;
  MatrixF diff, diff_log;
  ASSERT_TRUE(ComputeSmbrFromOutput(graph, prior, Softmax(z), false, ref,
                                    scale, &r, &diff));
  // Log-softmax output gives the same derivative.
  const MatrixF logy = Softmax(z).array().log().matrix();
  SmbrResult r_log;
  ASSERT_TRUE(ComputeSmbrFromOutput(graph, prior, logy, true, ref, scale,
                                    &r_log, &diff_log));
  EXPECT_NEAR(r.objective, r_log.objective, 1e-5);
  EXPECT_LT((diff - diff_log).cwiseAbs().maxCoeff(), 1e-5);
  const float eps = 1.0f / 128;
  double max_err = 0.0, max_d = 0.0;
  for (int32 t = 0; t < T; t++)
    for (int32 k = 0; k < P; k++) {
      MatrixF zp = z, zm = z;
      zp(t, k) += eps;
      zm(t, k) -= eps;
      SmbrResult rp, rm;
      ASSERT_TRUE(ComputeSmbrFromOutput(graph, prior, Softmax(zp), false,
                                        ref, scale, &rp, nullptr));
      ASSERT_TRUE(ComputeSmbrFromOutput(graph, prior, Softmax(zm), false,
                                        ref, scale, &rm, nullptr));
      const double fd = (rp.objective - rm.objective) / (2.0 * eps);
      max_err = std::max(max_err, std::abs(fd + diff(t, k)));
      max_d = std::max(max_d, std::abs(static_cast<double>(diff(t, k))));
    }
  EXPECT_GT(max_d, 1e-3);
  // Float softmax outputs carry ~1e-7 relative error, divided by 2 eps.
  EXPECT_LT(max_err, 2e-4 + 1e-3 * max_d);
}

}  // namespace
}  // namespace lipkit
