// nnet/nnet-train-test.cc -- training on a separable synthetic task,
// determinism, the newbob schedule and resuming.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "nnet/nnet-train.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "nnet/nnet-math.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

struct Utt {
  std::string key;
  MatrixF feats;
  Posterior targets;
};

class VectorSource : public FrameSource {
 public:
  explicit VectorSource(const std::vector<Utt> *utts) : utts_(utts) {}
  bool Next(std::string *key, MatrixF *feats, Posterior *targets) override {
    if (pos_ >= utts_->size()) return false;
    const Utt &u = (*utts_)[pos_++];
    *key = u.key;
    *feats = u.feats;
    *targets = u.targets;
    return true;
  }

 private:
  const std::vector<Utt> *utts_;
  size_t pos_ = 0;
};

// Four classes in segments of 5-14 frames; each class has its own mean in 6
// dims (far apart relative to the noise), shifted by an offset the global
// normalisation must remove.
std::vector<Utt> MakeData(int32 num_utts, uint32 seed) {
  GaussRandom rng(seed);
  const double means[4][6] = {{2, 0, 0, 0, 1, 0}, {0, 2, 0, 0, 0, 1},
                              {0, 0, 2, 0, -1, 0}, {0, 0, 0, 2, 0, -1}};
  std::vector<Utt> utts(num_utts);
  for (int32 u = 0; u < num_utts; u++) {
    Utt &utt = utts[u];
    utt.key = "utt" + std::to_string(u);
    std::vector<int32> ali;
    while (ali.size() < 60) {
      int32 c = static_cast<int32>(rng.Uniform() * 4);
      int32 len = 5 + static_cast<int32>(rng.Uniform() * 10);
      for (int32 i = 0; i < len; i++) ali.push_back(c);
    }
    utt.feats.resize(ali.size(), 6);
    for (size_t t = 0; t < ali.size(); t++)
      for (int32 d = 0; d < 6; d++)
        utt.feats(t, d) = 10.0 + means[ali[t]][d] + 0.5 * rng.Next();
    AlignmentToPosterior(ali, &utt.targets);
  }
  return utts;
}

/// hidden = 0: one SELU layer of 16; otherwise two of `hidden` (big enough
/// for the products and element-wise passes to be split over threads).
Nnet<float> MakeNnet(const std::vector<Utt> &data, int32 hidden = 0) {
  std::string layers = "<AffineTransform> <OutputDim> 16\n<Selu>\n";
  if (hidden > 0) {
    const std::string h = "<AffineTransform> <OutputDim> " +
                          std::to_string(hidden) + "\n<Selu>\n";
    layers = h + h;
  }
  std::istringstream proto(
      "<GlobalNormalize> <InputDim> 6\n"
      "<Splice> <LeftContext> 1 <RightContext> 1\n" + layers +
      "<AffineTransform> <OutputDim> 4\n<Softmax>\n");
  Nnet<float> nnet;
  InitNnetFromProto(proto, "proto", 1, &nnet);
  VectorD sum = VectorD::Zero(6), sum_sq = VectorD::Zero(6);
  double n = 0;
  for (const Utt &u : data) {
    MatrixD f = u.feats.cast<double>();
    sum += f.colwise().sum().transpose();
    sum_sq += f.array().square().matrix().colwise().sum().transpose();
    n += f.rows();
  }
  dynamic_cast<GlobalNormalize<float> &>(nnet.GetComponent(0))
      .SetFromStats(sum, sum_sq, n);
  return nnet;
}

NnetTrainOptions SmallOpts() {
  NnetTrainOptions o;
  o.minibatch_size = 16;
  o.randomizer_size = 200;
  o.learn_rate = 0.01;
  o.momentum = 0.5;
  return o;
}

TEST(CountScriptTargetFrames, AlignmentsAndPosteriorsOfAFeatureScript) {
  const std::string dir = ::testing::TempDir();
  std::ofstream(dir + "/count.scp") << "u1 feats.ark:10\nu3 feats.ark:99\n";
  std::ofstream(dir + "/count_ali.txt") << "u1 0 0 1\nu2 1 1\nu3 2 2 2 2 2\n";
  std::ofstream(dir + "/count_post.txt")
      << "u1 [ 0 1 ] [ 1 0.5 2 0.5 ]\nu2 [ 3 1 ]\nu3 [ 1 1 ] [ 1 1 ] [ 2 1 ]\n";
  EXPECT_EQ(CountScriptTargetFrames("scp:" + dir + "/count.scp",
                                    "ark:" + dir + "/count_ali.txt"),
            8);
  EXPECT_EQ(CountScriptTargetFrames("scp:" + dir + "/count.scp",
                                    "ark:" + dir + "/count_post.txt", true),
            5);
  // Unknown: features in an archive, or targets that can be read only once.
  EXPECT_EQ(CountScriptTargetFrames("ark:" + dir + "/whatever.ark",
                                    "ark:" + dir + "/count_ali.txt"),
            0);
  EXPECT_EQ(CountScriptTargetFrames("scp:" + dir + "/count.scp", "ark:-"), 0);
}

TEST(Train, SeparableTaskReachesHighAccuracy) {
  SetBlasThreads(1);
  std::vector<Utt> train = MakeData(40, 1), cv = MakeData(10, 2);
  Nnet<float> nnet = MakeNnet(train);
  NnetTrainOptions opts = SmallOpts();
  VectorSource cv0(&cv);
  EpochResult before = RunXentEpoch(&cv0, false, opts, 0, 0, 0, &nnet);
  for (int32 epoch = 1; epoch <= 3; epoch++) {
    VectorSource src(&train);
    RunXentEpoch(&src, true, opts, opts.learn_rate, epoch, 0, &nnet);
  }
  VectorSource cv1(&cv);
  EpochResult after = RunXentEpoch(&cv1, false, opts, 0, 0, 0, &nnet);
  // Chance is 25%; the classes are about 4 noise deviations apart.
  EXPECT_LT(before.stats.Accuracy(), 0.5);
  EXPECT_GT(after.stats.Accuracy(), 0.97);
  EXPECT_LT(after.stats.AvgLoss(), 0.15);
  EXPECT_EQ(after.stats.num_frames, before.stats.num_frames);
}

TEST(Train, DeterministicForSeedAndThreads) {
  std::vector<Utt> train = MakeData(20, 1);
  VectorF p[2][2];
  for (int32 threads = 1; threads <= 2; threads++) {
    SetBlasThreads(threads);
    for (int32 run = 0; run < 2; run++) {
      Nnet<float> nnet = MakeNnet(train, 1024);
      NnetTrainOptions opts = SmallOpts();
      opts.minibatch_size = 256;
      VectorSource src(&train);
      RunXentEpoch(&src, true, opts, 0.001, 42, 0, &nnet);
      nnet.GetParams(&p[threads - 1][run]);
    }
    EXPECT_EQ(p[threads - 1][0], p[threads - 1][1]) << threads << " thread(s)";
  }
  SetBlasThreads(1);
  // Two threads split the products differently, not the arithmetic: the
  // models agree closely (not bitwise; see nnet-parallel-test.cc).
  EXPECT_LT((p[0][0] - p[1][0]).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(Train, BadUtterancesAreCountedAndFailTheRun) {
  std::vector<Utt> train = MakeData(4, 1);
  train[1].feats(3, 2) = std::nanf("");
  train[2].targets.resize(10);  // 60+ feature frames vs 10 targets
  Nnet<float> nnet = MakeNnet(MakeData(4, 1));
  NnetTrainOptions opts = SmallOpts();
  VectorSource src(&train);
  EXPECT_THROW(RunXentEpoch(&src, true, opts, 0.01, 1, 0, &nnet), Error);
  opts.max_fail_frac = 0.5;
  VectorSource src2(&train);
  EpochResult r = RunXentEpoch(&src2, true, opts, 0.01, 1, 0, &nnet);
  EXPECT_EQ(r.num_done, 2);
  EXPECT_EQ(r.num_failed, 2);
}

std::string TempDir() {
  char dir[] = "/tmp/nnet-train-test-XXXXXX";
  EXPECT_TRUE(mkdtemp(dir) != nullptr);
  return dir;
}

TEST(TrainNewbob, HalvesAndResumesExactly) {
  SetBlasThreads(1);
  std::vector<Utt> train = MakeData(30, 1), cv = MakeData(8, 2);
  auto mk_tr = [&]() { return std::unique_ptr<FrameSource>(new VectorSource(&train)); };
  auto mk_cv = [&]() { return std::unique_ptr<FrameSource>(new VectorSource(&cv)); };
  NnetTrainOptions opts = SmallOpts();
  NewbobOptions nb;
  nb.max_iters = 5;
  nb.start_halving_impr = 0.5;  // halve from the second epoch on
  nb.end_halving_impr = -1.0;   // never stop early

  std::string straight = TempDir(), resumed = TempDir();
  Nnet<float> a = MakeNnet(train);
  TrainNewbob(mk_tr, mk_cv, opts, nb, straight, &a);
  Nnet<float> b = MakeNnet(train);
  nb.max_iters = 2;
  TrainNewbob(mk_tr, mk_cv, opts, nb, resumed, &b);
  nb.max_iters = 5;
  Nnet<float> c;  // the state in the directory supplies the model
  TrainNewbob(mk_tr, mk_cv, opts, nb, resumed, &c);
  VectorF pa, pc;
  a.GetParams(&pa);
  c.GetParams(&pc);
  EXPECT_EQ(pa, pc);

  NewbobState st;
  st.Read(straight + "/state");
  EXPECT_EQ(st.iter, 5);
  EXPECT_TRUE(st.halving);
  EXPECT_LT(st.learn_rate, opts.learn_rate);
  std::ifstream curve(straight + "/curve.tsv");
  std::string line;
  int32 lines = 0;
  while (std::getline(curve, line)) lines++;
  EXPECT_EQ(lines, 1 + 1 + 5);  // header, epoch 0, five epochs
  int rc = std::system(("rm -rf " + straight + " " + resumed).c_str());
  EXPECT_EQ(rc, 0);
}

}  // namespace
}  // namespace lipkit
