// nnet/nnet-regress-test.cc -- cutting an acoustic model at its bottleneck,
// freezing, target-column selection, utterance checks, the cache, and MAE
// training of the head (recovering a known linear map) with resume.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-regress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "base/log.h"
#include "nnet/nnet-math.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

Nnet<BaseFloat> FromProto(const std::string &proto, uint32 seed = 1) {
  std::istringstream is(proto);
  Nnet<BaseFloat> nnet;
  InitNnetFromProto(is, "test proto", seed, &nnet);
  return nnet;
}

// The paper's acoustic model in miniature.
const char *kAmProto =
    "<GlobalNormalize> <InputDim> 6\n"
    "<Splice> <LeftContext> 1 <RightContext> 1\n"
    "<TimeFreqConvolution> <NumFrames> 3 <PatchBins> 3 <PatchStep> 1 "
    "<NumFilters> 2\n"   // 0..2: 3, conv -> 8
    "<Selu>\n"            // 3
    "<AffineTransform> <OutputDim> 7\n"  // 4
    "<Selu>\n"            // 5
    "<AffineTransform> <OutputDim> 7\n"  // 6
    "<Selu>\n"            // 7
    "<LinearTransform> <OutputDim> 4\n"  // 8: the bottleneck
    "<AffineTransform> <OutputDim> 9\n"  // 9: classification layer
    "<Softmax>\n";                        // 10

TEST(FindBottleneck, PicksTheSmallestLinearLayerBelowTheClassifier) {
  EXPECT_EQ(FindBottleneck(FromProto(kAmProto)), 8);
}

TEST(FindBottleneck, PicksTheLastOfEqualSmallestLayers) {
  Nnet<BaseFloat> am = FromProto(
      "<AffineTransform> <InputDim> 5 <OutputDim> 3\n<Selu>\n"
      "<AffineTransform> <OutputDim> 6\n<Selu>\n"
      "<LinearTransform> <OutputDim> 3\n"
      "<AffineTransform> <OutputDim> 2\n<LogSoftmax>\n");
  EXPECT_EQ(FindBottleneck(am), 4);
}

TEST(FindBottleneck, FailsWithoutSoftmaxOrBottleneck) {
  // No softmax: not an acoustic model.
  EXPECT_THROW(FindBottleneck(FromProto(
                   "<AffineTransform> <InputDim> 5 <OutputDim> 3\n<Selu>\n"
                   "<AffineTransform> <OutputDim> 2\n")),
               Error);
  // Only the classification layer.
  EXPECT_THROW(FindBottleneck(FromProto(
                   "<Splice> <InputDim> 4 <LeftContext> 1 <RightContext> 1\n"
                   "<AffineTransform> <OutputDim> 3\n<Softmax>\n")),
               Error);
}

TEST(MakeRegressorBody, CutsAndFreezes) {
  Nnet<BaseFloat> am = FromProto(kAmProto), body;
  RegressorOptions opts;
  MakeRegressorBody(am, opts, &body);
  ASSERT_EQ(body.NumComponents(), 9);
  EXPECT_EQ(body.OutputDim(), 4);
  EXPECT_EQ(FirstTrainable(body), 9);  // nothing trainable
  VectorF p_am, p_body;
  body.GetParams(&p_body);
  am.GetParams(&p_am);
  // The classification layer's parameters (9 x 4 + 9) are gone, the rest
  // is unchanged.
  ASSERT_EQ(p_body.size(), p_am.size() - 45);
  EXPECT_EQ(p_body, p_am.head(p_body.size()));

  opts.unfreeze_top = 2;
  MakeRegressorBody(am, opts, &body);
  EXPECT_EQ(FirstTrainable(body), 6);  // components 6 and 8
  auto frozen = [&](int32 c) {
    return static_cast<const UpdatableComponent<BaseFloat> &>(
               body.GetComponent(c)).IsFrozen();
  };
  EXPECT_TRUE(frozen(2));
  EXPECT_TRUE(frozen(4));
  EXPECT_FALSE(frozen(6));
  EXPECT_FALSE(frozen(8));

  opts.unfreeze_top = 5;  // only 4 layers with parameters
  EXPECT_THROW(MakeRegressorBody(am, opts, &body), Error);
  opts.unfreeze_top = 0;
  opts.cut_at = 11;
  EXPECT_THROW(MakeRegressorBody(am, opts, &body), Error);
  opts.cut_at = 4;
  MakeRegressorBody(am, opts, &body);
  EXPECT_EQ(body.NumComponents(), 5);
  EXPECT_EQ(body.OutputDim(), 7);
}

TEST(MakeRegressorBody, RandomInitReinitialisesAndTrainsEverything) {
  Nnet<BaseFloat> am = FromProto(kAmProto), body, body2;
  RegressorOptions opts;
  opts.random_init = true;
  opts.seed = 5;
  MakeRegressorBody(am, opts, &body);
  MakeRegressorBody(am, opts, &body2);
  EXPECT_EQ(FirstTrainable(body), 2);
  VectorF p, p2, p_am;
  body.GetParams(&p);
  body2.GetParams(&p2);
  am.GetParams(&p_am);
  EXPECT_EQ(p, p2);  // seeded
  EXPECT_GT((p - p_am.head(p.size())).cwiseAbs().maxCoeff(), 0.1f);
  // The normalisation is data, not a layer: it is kept.
  const auto &n1 =
      static_cast<const GlobalNormalize<BaseFloat> &>(body.GetComponent(0));
  const auto &n0 =
      static_cast<const GlobalNormalize<BaseFloat> &>(am.GetComponent(0));
  EXPECT_EQ(n1.mean(), n0.mean());
  // LeCun scale: the 7 x 8 layer's weights have variance near 1/8.
  const MatrixF &w = static_cast<const UpdatableComponent<BaseFloat> &>(
                         body.GetComponent(4)).weights();
  const double var = w.cast<double>().array().square().mean();
  EXPECT_NEAR(var, 1.0 / 8, 0.08);
}

TEST(MakeRegressorBody, ContextSplicesTheBottleneck) {
  Nnet<BaseFloat> am = FromProto(kAmProto), plain, body;
  RegressorOptions opts;
  MakeRegressorBody(am, opts, &plain);
  opts.context = "-2,0,3";
  MakeRegressorBody(am, opts, &body);
  ASSERT_EQ(body.NumComponents(), 10);
  EXPECT_STREQ(body.GetComponent(9).Type(), "<Splice>");
  EXPECT_EQ(body.OutputDim(), 12);
  EXPECT_EQ(body.FrameLocalBegin(), 10);  // the cache holds the context
  GaussRandom rng(4);
  MatrixF f(8, 6), bn, out;
  for (Eigen::Index r = 0; r < f.rows(); r++)
    for (Eigen::Index c = 0; c < f.cols(); c++) f(r, c) = rng.Next();
  plain.Feedforward(f, &bn);
  body.Feedforward(f, &out);
  const int32 offsets[] = {-2, 0, 3};
  for (int32 t = 0; t < 8; t++)
    for (int32 j = 0; j < 3; j++) {
      const int32 s = std::min(std::max(t + offsets[j], 0), 7);
      EXPECT_EQ(out.block(t, 4 * j, 1, 4), bn.row(s)) << t << " " << j;
    }
  for (const char *bad : {"", "0,0", "1,-1", "a", "-200,0", "0,"}) {
    opts.context = bad;
    EXPECT_THROW(MakeRegressorBody(am, opts, &body), Error) << bad;
  }
  opts.context = "-1,0,1";
  opts.unfreeze_top = 1;  // would train below a whole-utterance component
  EXPECT_THROW(opts.Validate(), Error);
  opts.unfreeze_top = 0;
  opts.random_init = true;
  EXPECT_THROW(opts.Validate(), Error);
}

std::string WriteTemp(const std::string &name, const std::string &text) {
  std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ResolveTargetColumns, NamesFilesListsAndIndices) {
  const std::string all = WriteTemp("names_all.txt",
                                    "# a comment\njawOpen\nmouthClose\n"
                                    "eyeBlinkLeft\nmouthFunnel\n");
  const std::string speech =
      WriteTemp("names_speech.txt", "jawOpen\nmouthFunnel # trailing\n");
  std::vector<int32> cols;
  std::vector<std::string> names;
  ResolveTargetColumns(speech, all, &cols, &names);
  EXPECT_EQ(cols, (std::vector<int32>{0, 3}));
  EXPECT_EQ(names, (std::vector<std::string>{"jawOpen", "mouthFunnel"}));
  ResolveTargetColumns("mouthClose,jawOpen", all, &cols, &names);
  EXPECT_EQ(cols, (std::vector<int32>{1, 0}));
  ResolveTargetColumns("0:1,3", "", &cols, &names);
  EXPECT_EQ(cols, (std::vector<int32>{0, 1, 3}));
  EXPECT_TRUE(names.empty());
  ResolveTargetColumns("", all, &cols, &names);
  EXPECT_TRUE(cols.empty());
  EXPECT_EQ(names.size(), 4u);
  EXPECT_THROW(ResolveTargetColumns("tongueOut", all, &cols, &names), Error);
  EXPECT_THROW(ResolveTargetColumns("jawOpen", "", &cols, &names), Error);
  EXPECT_THROW(ResolveTargetColumns("0,0", "", &cols, &names), Error);
  EXPECT_THROW(ResolveTargetColumns("4", all, &cols, &names), Error);
  EXPECT_THROW(ResolveTargetColumns("/no/such/names.txt", all, &cols, &names),
               Error);
}

TEST(PrepareRegressUtterance, TrimsWithinToleranceAndNamesTheKey) {
  MatrixF f = MatrixF::Ones(10, 3), t = MatrixF::Zero(11, 4);
  std::vector<int32> cols = {3, 1};
  EXPECT_EQ(PrepareRegressUtterance("u1", 3, cols, -1, 2, &f, &t), "");
  EXPECT_EQ(f.rows(), 10);
  EXPECT_EQ(t.rows(), 10);
  EXPECT_EQ(t.cols(), 2);

  f = MatrixF::Ones(10, 3);
  t = MatrixF::Zero(14, 4);
  std::string why = PrepareRegressUtterance("u2", 3, {}, -1, 2, &f, &t);
  EXPECT_NE(why.find("u2"), std::string::npos);
  EXPECT_NE(why.find("10 feature frames but 14 target frames"),
            std::string::npos) << why;

  f = MatrixF::Ones(10, 3);
  t = MatrixF::Zero(10, 4);
  t(6, 2) = std::nanf("");
  why = PrepareRegressUtterance("u3", 3, {}, -1, 2, &f, &t);
  EXPECT_NE(why.find("u3: targets contain NaN"), std::string::npos) << why;
  f = MatrixF::Ones(10, 2);
  t = MatrixF::Zero(10, 4);
  why = PrepareRegressUtterance("u4", 3, {}, -1, 2, &f, &t);
  EXPECT_NE(why.find("u4: features have dim 2, the model expects 3"),
            std::string::npos) << why;
  f = MatrixF::Ones(10, 3);
  t = MatrixF::Zero(10, 5);
  why = PrepareRegressUtterance("u5", 3, {}, 4, 2, &f, &t);
  EXPECT_NE(why.find("u5: targets have 5 columns"), std::string::npos) << why;
}

TEST(TargetMedian, ExactOnSmallSetsBoundedOnLargeOnes) {
  TargetMedian m;
  MatrixF t(5, 2);
  t << 1, 10, 5, 20, 2, 30, 4, 40, 3, 50;
  m.Add(t);
  VectorF med;
  m.Get(&med);
  EXPECT_EQ(med(0), 3.0f);
  EXPECT_EQ(med(1), 30.0f);
  // 10000 rows 0..9999 through a 100-row sample: the median stays within
  // the sampling stride of the true one.
  TargetMedian small(100);
  MatrixF big(10000, 1);
  for (int32 i = 0; i < 10000; i++) big(i, 0) = i;
  small.Add(big);
  small.Get(&med);
  EXPECT_NEAR(med(0), 4999.5, 128);
  TargetMedian empty;
  EXPECT_THROW(empty.Get(&med), Error);
}

TEST(RegressCache, SpillsBeyondTheBudgetAndReadsEverythingBack) {
  const std::string spill = ::testing::TempDir() + "/regress-cache.ark";
  std::multiset<float> expected, got;
  {
    // Each utterance is 4 frames x (3 + 1) floats = 64 bytes: two fit.
    RegressCache cache(150, spill);
    for (int32 u = 0; u < 5; u++) {
      MatrixF x = MatrixF::Constant(4, 3, u), t = MatrixF::Constant(4, 1, 10 * u);
      cache.Add("utt" + std::to_string(u), x, t);
      expected.insert(u);
    }
    cache.Finish();
    EXPECT_EQ(cache.MemoryBytes(), 128u);
    EXPECT_EQ(cache.NumFrames(), 20);
    EXPECT_EQ(access(spill.c_str(), F_OK), 0);
    for (uint32 seed : {0u, 9u}) {
      got.clear();
      cache.ForEach(seed, [&](const MatrixF &x, const MatrixF &t) {
        EXPECT_EQ(x.rows(), 4);
        EXPECT_EQ(t(0, 0), 10 * x(0, 0));
        got.insert(x(0, 0));
      });
      EXPECT_EQ(got, expected);
    }
  }
  EXPECT_NE(access(spill.c_str(), F_OK), 0);  // scratch, removed
  RegressCache no_disk(100, "");
  no_disk.Add("a", MatrixF::Zero(4, 3), MatrixF::Zero(4, 1));
  EXPECT_THROW(no_disk.Add("b", MatrixF::Zero(4, 3), MatrixF::Zero(4, 1)),
               Error);
}

// Writes a Kaldi text archive of the matrices.
void WriteTextArchive(const std::string &path,
                      const std::vector<std::pair<std::string, MatrixF>> &m) {
  std::ofstream os(path);
  for (const auto &kv : m) {
    os << kv.first << "  [\n";
    for (Eigen::Index r = 0; r < kv.second.rows(); r++) {
      os << " ";
      for (Eigen::Index c = 0; c < kv.second.cols(); c++)
        os << " " << kv.second(r, c);
      os << (r + 1 == kv.second.rows() ? " ]\n" : "\n");
    }
  }
}

TEST(RegressDataSets, CachedAndRecomputedPassesDeliverTheSameFrames) {
  Nnet<BaseFloat> body = FromProto(
      "<AffineTransform> <InputDim> 3 <OutputDim> 4\n<Selu>\n"
      "<LinearTransform> <OutputDim> 2\n", 4);
  for (int32 c : {0, 2}) body.SetFrozen(c, true);
  GaussRandom rng(8);
  std::vector<std::pair<std::string, MatrixF>> feats, targets;
  for (int32 u = 0; u < 5; u++) {
    MatrixF f(6 + u, 3), t(6 + u, 2);
    for (Eigen::Index i = 0; i < f.size(); i++) f.data()[i] = rng.Next();
    for (Eigen::Index i = 0; i < t.size(); i++) t.data()[i] = rng.Uniform();
    if (u == 3) t.conservativeResize(t.rows() + 1, Eigen::NoChange);  // trimmed
    feats.emplace_back("u" + std::to_string(u), f);
    targets.emplace_back("u" + std::to_string(u), t);
  }
  const std::string dir = ::testing::TempDir();
  WriteTextArchive(dir + "/ds-feats.ark", feats);
  WriteTextArchive(dir + "/ds-targets.ark", targets);
  MaeTrainOptions topts;
  // Sum over frames of (output, target) products: the same multiset of
  // frames gives the same sums in any order.
  auto collect = [&](const RegressPass &pass, double *frames, double *sum) {
    *frames = *sum = 0;
    pass(5, [&](const MatrixF &x, const MatrixF &t) {
      ASSERT_EQ(x.cols(), 2);
      ASSERT_EQ(x.rows(), t.rows());
      *frames += x.rows();
      *sum += (x.cast<double>().array() * t.cast<double>().array()).sum();
    });
  };
  double f_cache, s_cache, f_stream, s_stream, f_cv, s_cv;
  RegressDataOptions dopts;
  dopts.held_out_utts = 1;
  RegressDataSets cached(dopts, topts, "ark:" + dir + "/ds-feats.ark",
                         "ark:" + dir + "/ds-targets.ark", {}, "", body, 3);
  dopts.cache_mb = 0;
  RegressDataSets streamed(dopts, topts, "ark:" + dir + "/ds-feats.ark",
                           "ark:" + dir + "/ds-targets.ark", {}, "", body, 3);
  collect(cached.Train(), &f_cache, &s_cache);
  collect(streamed.Train(), &f_stream, &s_stream);
  EXPECT_EQ(f_cache, 7 + 8 + 9 + 10);  // u0 held out
  EXPECT_EQ(cached.TrainFrames(), 34);
  EXPECT_EQ(f_stream, f_cache);
  EXPECT_NEAR(s_stream, s_cache, 1e-4);
  collect(cached.HeldOut(), &f_cv, &s_cv);
  EXPECT_EQ(f_cv, 6);
  VectorF m1, m2;
  cached.GetTargetMedian(&m1);
  streamed.GetTargetMedian(&m2);
  EXPECT_EQ(m1, m2);
  // Without a held-out set there is no held-out pass.
  dopts.held_out_utts = 0;
  RegressDataSets no_cv(dopts, topts, "ark:" + dir + "/ds-feats.ark",
                        "ark:" + dir + "/ds-targets.ark", {}, "", body, 3);
  EXPECT_FALSE(no_cv.HaveHeldOut());
  EXPECT_FALSE(static_cast<bool>(no_cv.HeldOut()));
}

// Frames whose targets are an exact linear map of the frozen body's
// bottleneck output: MAE training of the head must find the map.
struct Synthetic {
  Nnet<BaseFloat> nnet;  // body + head
  RegressCache train{1 << 26, ""}, heldout{1 << 26, ""};
  MatrixF map;           // targets = bottleneck * map^T + offset
  VectorF offset;
  int32 begin = 0;
};

void MakeSynthetic(Synthetic *s, const RegressorOptions &ropts) {
  Nnet<BaseFloat> am = FromProto(
      "<AffineTransform> <InputDim> 6 <OutputDim> 10\n<Selu>\n"
      "<LinearTransform> <OutputDim> 5\n"
      "<AffineTransform> <OutputDim> 8\n<Softmax>\n", 3);
  MakeRegressorBody(am, ropts, &s->nnet);
  s->begin = FirstTrainable(s->nnet);
  GaussRandom rng(21);
  s->map.resize(3, 5);
  s->offset.resize(3);
  for (int32 i = 0; i < 3; i++) {
    s->offset(i) = 0.5 + 0.1 * i;
    for (int32 j = 0; j < 5; j++) s->map(i, j) = 0.3 * rng.Next();
  }
  TargetMedian median;
  for (int32 u = 0; u < 24; u++) {
    MatrixF f(50, 6), bn, x;
    for (int32 r = 0; r < 50; r++)
      for (int32 c = 0; c < 6; c++) f(r, c) = rng.Next();
    s->nnet.Feedforward(f, &bn);
    MatrixF t = bn * s->map.transpose();
    t.rowwise() += s->offset.transpose();
    s->nnet.Feedforward(f, &x, 0, s->begin);
    (u < 20 ? s->train : s->heldout).Add("u" + std::to_string(u), x, t);
    if (u < 20) median.Add(t);
  }
  VectorF bias;
  median.Get(&bias);
  AppendRegressionHead(bias, 0.0, 1, &s->nnet);
  s->begin = std::min(s->begin, s->nnet.NumComponents() - 1);
}

RegressPass PassOf(const RegressCache &cache) {
  return [&cache](uint32 seed,
                  const std::function<void(const MatrixF &, const MatrixF &)>
                      &fn) { cache.ForEach(seed, fn); };
}

MaeTrainOptions SyntheticOptions() {
  MaeTrainOptions opts;
  opts.minibatch_size = 32;
  opts.randomizer_size = 2000;
  opts.learn_rate = 0.5;
  opts.momentum = 0.9;
  return opts;
}

TEST(TrainMaeNewbob, HeadRecoversAKnownLinearMap) {
  Synthetic s;
  MakeSynthetic(&s, RegressorOptions());
  const MaeTrainOptions opts = SyntheticOptions();
  NewbobOptions newbob;
  newbob.max_iters = 40;
  newbob.end_halving_impr = 1e-4;
  const double mae0 =
      RunMaeEpoch(PassOf(s.heldout), false, opts, 0, 0, 0, s.begin, &s.nnet)
          .stats.Mae();
  VectorF frozen_before, frozen_after;
  TrainMaeNewbob(PassOf(s.train), PassOf(s.heldout), opts, newbob, "",
                 s.begin, &s.nnet);
  const double mae =
      RunMaeEpoch(PassOf(s.heldout), false, opts, 0, 0, 0, s.begin, &s.nnet)
          .stats.Mae();
  // Starting from the median (MAE of the order of the targets' spread),
  // the held-out MAE must fall to a small fraction of it.
  EXPECT_GT(mae0, 0.1);
  EXPECT_LT(mae, 0.01 * mae0) << "initial " << mae0 << ", final " << mae;
  const auto &head = static_cast<const UpdatableComponent<BaseFloat> &>(
      s.nnet.GetComponent(s.nnet.NumComponents() - 1));
  EXPECT_LT((head.weights() - s.map).cwiseAbs().maxCoeff(), 0.02)
      << head.weights() << "\nvs\n" << s.map;
  EXPECT_LT((head.bias() - s.offset).cwiseAbs().maxCoeff(), 0.02);
}

// Targets that no linear map of the bottleneck gives (|x0| + |x1|): the
// head with a hidden SELU layer must fit them far better than the linear one.
TEST(TrainMaeNewbob, HiddenHeadFitsWhatALinearHeadCannot) {
  Nnet<BaseFloat> am = FromProto(
      "<AffineTransform> <InputDim> 4 <OutputDim> 8\n<Selu>\n"
      "<LinearTransform> <OutputDim> 4\n"
      "<AffineTransform> <OutputDim> 8\n<Softmax>\n", 3);
  auto held_out_mae = [&](int32 hidden) {
    Nnet<BaseFloat> nnet;
    MakeRegressorBody(am, RegressorOptions(), &nnet);
    RegressCache train(1 << 26, ""), heldout(1 << 26, "");
    TargetMedian median;
    GaussRandom data_rng(17);
    for (int32 u = 0; u < 24; u++) {
      MatrixF f(100, 4), bn;
      for (Eigen::Index r = 0; r < f.rows(); r++)
        for (Eigen::Index c = 0; c < f.cols(); c++) f(r, c) = data_rng.Next();
      nnet.Feedforward(f, &bn);
      MatrixF t(100, 1);
      t.col(0) = bn.col(0).cwiseAbs() + bn.col(1).cwiseAbs();
      (u < 20 ? train : heldout).Add("u" + std::to_string(u), bn, t);
      if (u < 20) median.Add(t);
    }
    const int32 begin = nnet.NumComponents();
    if (hidden > 0) AppendHeadHiddenLayer(hidden, 5, &nnet);
    VectorF bias;
    median.Get(&bias);
    AppendRegressionHead(bias, 0.0, 1, &nnet);
    MaeTrainOptions opts = SyntheticOptions();
    opts.learn_rate = 0.05;
    NewbobOptions newbob;
    newbob.max_iters = 30;
    TrainMaeNewbob(PassOf(train), PassOf(heldout), opts, newbob, "", begin,
                   &nnet);
    return RunMaeEpoch(PassOf(heldout), false, opts, 0, 0, 0, begin, &nnet)
        .stats.Mae();
  };
  const double linear = held_out_mae(0), hidden = held_out_mae(16);
  EXPECT_LT(hidden, 0.5 * linear) << "linear " << linear << ", hidden "
                                  << hidden;
}

TEST(TrainMaeNewbob, OnlyTrainableComponentsChange) {
  RegressorOptions ropts;
  ropts.unfreeze_top = 1;  // the bottleneck trains too
  Synthetic s;
  MakeSynthetic(&s, ropts);
  ASSERT_EQ(s.begin, 2);
  const VectorF w0 = Eigen::Map<const VectorF>(
      static_cast<const UpdatableComponent<BaseFloat> &>(s.nnet.GetComponent(0))
          .weights().data(), 60);
  const MatrixF bn0 = static_cast<const UpdatableComponent<BaseFloat> &>(
                          s.nnet.GetComponent(2)).weights();
  NewbobOptions newbob;
  newbob.max_iters = 3;
  MaeTrainOptions opts = SyntheticOptions();
  opts.learn_rate = 0.05;
  TrainMaeNewbob(PassOf(s.train), PassOf(s.heldout), opts, newbob, "",
                 s.begin, &s.nnet);
  const auto &c0 =
      static_cast<const UpdatableComponent<BaseFloat> &>(s.nnet.GetComponent(0));
  EXPECT_EQ(Eigen::Map<const VectorF>(c0.weights().data(), 60), w0);
  const auto &c2 =
      static_cast<const UpdatableComponent<BaseFloat> &>(s.nnet.GetComponent(2));
  EXPECT_GT((c2.weights() - bn0).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(TrainMaeNewbob, ResumedRunEqualsUninterruptedRun) {
  const std::string dir = ::testing::TempDir() + "/regress-resume";
  (void)std::system(("rm -rf " + dir).c_str());
  NewbobOptions newbob;
  const MaeTrainOptions opts = SyntheticOptions();
  Synthetic a, b;
  MakeSynthetic(&a, RegressorOptions());
  MakeSynthetic(&b, RegressorOptions());
  newbob.max_iters = 2;
  TrainMaeNewbob(PassOf(a.train), PassOf(a.heldout), opts, newbob, dir,
                 a.begin, &a.nnet);
  Synthetic a2;
  MakeSynthetic(&a2, RegressorOptions());
  newbob.max_iters = 4;
  TrainMaeNewbob(PassOf(a2.train), PassOf(a2.heldout), opts, newbob, dir,
                 a2.begin, &a2.nnet);
  TrainMaeNewbob(PassOf(b.train), PassOf(b.heldout), opts, newbob, "",
                 b.begin, &b.nnet);
  VectorF pa, pb;
  a2.nnet.GetParams(&pa);
  b.nnet.GetParams(&pb);
  EXPECT_EQ(pa, pb);
  std::ifstream curve(dir + "/curve.tsv");
  int32 lines = 0;
  std::string line;
  while (std::getline(curve, line)) lines++;
  EXPECT_EQ(lines, 6);  // header, epoch 0, epochs 1..4
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

// Half the training utterances have targets shifted by +1 and weigh 0: with
// the weights the head learns the true map as if they were not there;
// without them it is pulled off.
TEST(TrainMaeNewbob, FrameWeightsLeaveZeroWeightFramesOut) {
  auto train = [](bool use_weights) {
    Synthetic s;
    MakeSynthetic(&s, RegressorOptions());
    RegressCache weighted(1 << 26, "");
    int32 u = 0;
    s.train.ForEach(0, [&](const MatrixF &x, const MatrixF &t) {
      const bool bad = (u++ % 2 == 1);
      MatrixF tw(t.rows(), t.cols() + (use_weights ? 1 : 0));
      tw.leftCols(t.cols()) = t.array() + (bad ? 1.0f : 0.0f);
      if (use_weights) tw.col(t.cols()).setConstant(bad ? 0.0f : 1.0f);
      weighted.Add("u" + std::to_string(u), x, tw);
    });
    weighted.Finish();
    MaeTrainOptions opts = SyntheticOptions();
    opts.learn_rate = 0.1;  // the weighted frames' gradient is doubled
    NewbobOptions newbob;
    newbob.max_iters = 60;
    newbob.end_halving_impr = 1e-4;
    TrainMaeNewbob(PassOf(weighted), PassOf(s.heldout), opts, newbob, "", s.begin,
                   &s.nnet);
    return RunMaeEpoch(PassOf(s.heldout), false, opts, 0, 0, 0, s.begin, &s.nnet)
        .stats.Mae();
  };
  const double with = train(true), without = train(false);
  EXPECT_LT(with, 0.02) << "weighted " << with << ", unweighted " << without;
  EXPECT_GT(without, 5 * with) << "weighted " << with << ", unweighted " << without;
}

// Zero weights on every frame, applied to output column 1 only: that row
// of the head and its bias stay where they started, the other rows learn.
TEST(TrainMaeNewbob, FrameWeightsScaleOnlyTheWeightedColumns) {
  Synthetic s;
  MakeSynthetic(&s, RegressorOptions());
  RegressCache zero(1 << 26, "");
  int32 u = 0;
  s.train.ForEach(0, [&](const MatrixF &x, const MatrixF &t) {
    MatrixF tw(t.rows(), t.cols() + 1);
    tw.leftCols(t.cols()) = t;
    tw.col(t.cols()).setZero();
    zero.Add("u" + std::to_string(u++), x, tw);
  });
  zero.Finish();
  MaeTrainOptions opts = SyntheticOptions();
  opts.weighted_columns = {1};
  NewbobOptions newbob;
  newbob.max_iters = 5;
  const auto head = [&]() -> const UpdatableComponent<BaseFloat> & {
    return static_cast<const UpdatableComponent<BaseFloat> &>(
        s.nnet.GetComponent(s.nnet.NumComponents() - 1));
  };
  const MatrixF w0 = head().weights();
  const VectorF b0 = head().bias();
  TrainMaeNewbob(PassOf(zero), PassOf(s.heldout), opts, newbob, "", s.begin,
                 &s.nnet);
  EXPECT_EQ(head().weights().row(1), w0.row(1));
  EXPECT_EQ(head().bias()(1), b0(1));
  EXPECT_GT((head().weights().row(0) - w0.row(0)).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT((head().weights().row(2) - w0.row(2)).cwiseAbs().maxCoeff(), 1e-3);
  opts.weighted_columns = {3};  // the head has 3 outputs
  EXPECT_THROW(RunMaeEpoch(PassOf(zero), true, opts, 0.1, 1, 0, s.begin, &s.nnet),
               Error);
}

TEST(ResolveWeightedColumns, NamesAndIndicesOfTheLearnedColumns) {
  const std::vector<std::string> names = {"jawOpen", "mouthClose", "mouthPucker"};
  EXPECT_EQ(ResolveWeightedColumns("mouthPucker,mouthClose", names, 3),
            std::vector<int32>({1, 2}));
  EXPECT_EQ(ResolveWeightedColumns("0,mouthPucker", names, 3),
            std::vector<int32>({0, 2}));
  EXPECT_EQ(ResolveWeightedColumns("2", {}, 3), std::vector<int32>({2}));
  EXPECT_THROW(ResolveWeightedColumns("mouthSmileLeft", names, 3), Error);
  EXPECT_THROW(ResolveWeightedColumns("3", names, 3), Error);
  EXPECT_THROW(ResolveWeightedColumns("1,mouthClose", names, 3), Error);
  EXPECT_THROW(ResolveWeightedColumns(",", names, 3), Error);
}

// --frame-weights: the training pass carries each frame's weight as one more
// target column, the held-out pass does not; a negative weight is an error
// naming the key, the frame and the table.
TEST(RegressDataSets, FrameWeightsRideAlongAsALastTargetColumn) {
  Nnet<BaseFloat> body = FromProto(
      "<AffineTransform> <InputDim> 3 <OutputDim> 4\n<Selu>\n"
      "<LinearTransform> <OutputDim> 2\n", 4);
  for (int32 c : {0, 2}) body.SetFrozen(c, true);
  std::vector<std::pair<std::string, MatrixF>> feats, targets;
  std::ostringstream w;
  for (int32 u = 0; u < 3; u++) {
    MatrixF f = MatrixF::Constant(4, 3, 0.1f * u), t = MatrixF::Constant(4, 2, 0.5f);
    feats.emplace_back("u" + std::to_string(u), f);
    targets.emplace_back("u" + std::to_string(u), t);
    w << "u" << u << " [ " << u << " " << u + 1 << " " << u + 2 << " " << u + 3 << " ]\n";
  }
  const std::string dir = ::testing::TempDir();
  WriteTextArchive(dir + "/fw-feats.ark", feats);
  WriteTextArchive(dir + "/fw-targets.ark", targets);
  std::ofstream(dir + "/fw-weights.ark") << w.str();
  MaeTrainOptions topts;
  RegressDataOptions dopts;
  dopts.held_out_utts = 1;
  dopts.frame_weights = "ark,t:" + dir + "/fw-weights.ark";
  RegressDataSets sets(dopts, topts, "ark:" + dir + "/fw-feats.ark",
                       "ark:" + dir + "/fw-targets.ark", {}, "", body, 3);
  std::vector<float> seen;
  sets.Train()(0, [&](const MatrixF &, const MatrixF &t) {
    ASSERT_EQ(t.cols(), 3);
    for (Eigen::Index r = 0; r < t.rows(); ++r) seen.push_back(t(r, 2));
  });
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<float>{1, 2, 2, 3, 3, 4, 4, 5}));  // u1 and u2
  sets.HeldOut()(0, [&](const MatrixF &, const MatrixF &t) { EXPECT_EQ(t.cols(), 2); });
  VectorF median;
  sets.GetTargetMedian(&median);
  EXPECT_EQ(median.size(), 2);
  std::ofstream(dir + "/fw-bad.ark") << "u1 [ 1 -1 1 1 ]\nu2 [ 1 1 1 1 ]\n";
  dopts.frame_weights = "ark,t:" + dir + "/fw-bad.ark";
  try {
    RegressDataSets bad(dopts, topts, "ark:" + dir + "/fw-feats.ark",
                        "ark:" + dir + "/fw-targets.ark", {}, "", body, 3);
    ADD_FAILURE() << "a negative frame weight was accepted";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("utterance u1: frame weight -1 at frame 1 in ark,t:"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lipkit
