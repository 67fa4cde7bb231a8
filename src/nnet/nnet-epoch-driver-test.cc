// nnet/nnet-epoch-driver-test.cc -- the schedule over a scripted objective:
// newbob accepts, rejects, halves and stops on given held-out losses; a run
// resumed from its state file ends where an uninterrupted one does; an
// epoch finished from outside (data-parallel) equals one run inside.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-epoch-driver.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "base/log.h"
#include "nnet/nnet-proto.h"

namespace lipkit {
namespace {

// Training adds 1 to every parameter, so a model says how many epochs led
// to it; the held-out loss of epoch N is losses[N], whatever the model.
class ScriptedObjective : public EpochObjective {
 public:
  explicit ScriptedObjective(const std::vector<double> &losses,
                             bool heldout = true)
      : losses_(losses), heldout_(heldout) {}
  const char *Name() const override { return "loss"; }
  const char *CurveName() const override { return "loss"; }
  bool HasHeldOut() const override { return heldout_; }
  EpochStats Train(int32 iter, double learn_rate, int64,
                   Nnet<BaseFloat> *nnet) override {
    VectorF p;
    nnet->GetParams(&p);
    p.array() += 1.0f;
    nnet->SetParams(p);
    train_iters.push_back(iter);
    learn_rates.push_back(learn_rate);
    if (iter - 1 < static_cast<int32>(train_losses.size()))
      train_loss = train_losses[iter - 1];
    if (iter == nan_param_iter) {
      p(0) = std::numeric_limits<float>::quiet_NaN();
      nnet->SetParams(p);
    }
    EpochStats s;
    s.loss = s.objective = train_loss;
    s.frames = 100;
    s.seconds = 1;
    return s;
  }
  EpochStats HeldOut(int32 iter, Nnet<BaseFloat> *) override {
    EpochStats s;
    s.loss = s.objective = losses_.at(iter);
    s.accuracy = 50;
    s.frames = 10;
    return s;
  }
  std::vector<int32> train_iters;
  std::vector<double> learn_rates;
  double train_loss = 1.0;
  std::vector<double> train_losses;  ///< per epoch, if given
  int32 nan_param_iter = -1;         ///< this epoch leaves a NaN parameter

 private:
  std::vector<double> losses_;
  bool heldout_;
};

Nnet<BaseFloat> MakeNnet() {
  std::istringstream proto("<AffineTransform> <InputDim> 2 <OutputDim> 2\n");
  Nnet<BaseFloat> nnet;
  InitNnetFromProto(proto, "proto", 1, &nnet);
  VectorF p = VectorF::Zero(nnet.NumParams());
  nnet.SetParams(p);
  return nnet;
}

// How many training epochs led to the model (every parameter says it).
float EpochsIn(const Nnet<BaseFloat> &nnet) {
  VectorF p;
  nnet.GetParams(&p);
  EXPECT_EQ(p.minCoeff(), p.maxCoeff());
  return p(0);
}

std::string TempDir(const char *name) {
  std::string dir = ::testing::TempDir() + "/epoch-driver-" + name + "-" +
                    std::to_string(getpid());
  EXPECT_EQ(std::system(("rm -rf " + dir).c_str()), 0);
  return dir;
}

std::vector<std::string> CurveStatus(const std::string &dir) {
  std::ifstream is(dir + "/curve.tsv");
  std::vector<std::string> status;
  std::string line;
  while (std::getline(is, line)) {
    if (line[0] == '#') continue;
    std::istringstream fields(line);
    std::string f;
    for (int32 i = 0; i < 7; i++) std::getline(fields, f, '\t');
    status.push_back(f);
  }
  return status;
}

EpochDriverOptions NewbobOpts(const std::string &dir) {
  EpochDriverOptions o;
  o.learn_rate = 0.8;
  o.dir = dir;
  o.newbob.max_iters = 10;
  o.newbob.start_halving_impr = 0.1;
  o.newbob.end_halving_impr = 0.01;
  return o;
}

// Held-out: 10 -> 8 (accepted, 20% better) -> 9 (rejected, halving starts)
// -> 7.9 (accepted, 1.25% better: halve again) -> 7.89 (accepted, 0.13%
// better while halving: stop).
const std::vector<double> kLosses = {10, 8, 9, 7.9, 7.89, 1, 1};

TEST(EpochDriver, NewbobAcceptsRejectsHalvesAndStops) {
  const std::string dir = TempDir("newbob");
  ScriptedObjective obj(kLosses);
  Nnet<BaseFloat> nnet = MakeNnet();
  RunEpochs(NewbobOpts(dir), &obj, &nnet);
  EXPECT_EQ(obj.train_iters, (std::vector<int32>{1, 2, 3, 4}));
  EXPECT_EQ(obj.learn_rates, (std::vector<double>{0.8, 0.8, 0.4, 0.2}));
  // Epoch 2 was rejected: epoch 3 trained from epoch 1's model.
  EXPECT_EQ(EpochsIn(nnet), 3.0f);
  EXPECT_EQ(CurveStatus(dir),
            (std::vector<std::string>{"initial", "accepted", "rejected",
                                      "accepted", "accepted"}));
  NewbobState st;
  st.Read(dir + "/state");
  EXPECT_EQ(st.iter, 4);
  EXPECT_TRUE(st.done && st.halving);
  EXPECT_EQ(st.best_model, "nnet.iter4");
  EXPECT_DOUBLE_EQ(st.loss, 7.89);
  EXPECT_DOUBLE_EQ(st.learn_rate, 0.2);
  std::ifstream rejected(dir + "/nnet.iter2");
  EXPECT_FALSE(rejected.good());  // a rejected epoch's model is not kept
  Nnet<BaseFloat> best;
  best.Read(dir + "/nnet.iter4");
  EXPECT_EQ(EpochsIn(best), 3.0f);
  std::ifstream state(dir + "/state");
  std::string text((std::istreambuf_iterator<char>(state)),
                   std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("finished 1"), std::string::npos);
}

TEST(EpochDriver, ResumesFromItsStateFileWhereTheRunStopped) {
  const std::string dir = TempDir("resume");
  EpochDriverOptions opts = NewbobOpts(dir);
  opts.newbob.max_iters = 2;
  ScriptedObjective first(kLosses);
  Nnet<BaseFloat> a = MakeNnet();
  RunEpochs(opts, &first, &a);
  EXPECT_EQ(first.train_iters, (std::vector<int32>{1, 2}));
  opts.newbob.max_iters = 10;
  ScriptedObjective second(kLosses);
  Nnet<BaseFloat> b;  // the state supplies the model
  RunEpochs(opts, &second, &b);
  EXPECT_EQ(second.train_iters, (std::vector<int32>{3, 4}));
  EXPECT_EQ(second.learn_rates, (std::vector<double>{0.4, 0.2}));
  EXPECT_EQ(EpochsIn(b), 3.0f);
  EXPECT_EQ(CurveStatus(dir).size(), 5u);
  // A finished run resumed does nothing.
  ScriptedObjective third(kLosses);
  Nnet<BaseFloat> c;
  RunEpochs(opts, &third, &c);
  EXPECT_TRUE(third.train_iters.empty());
  EXPECT_EQ(EpochsIn(c), 3.0f);
}

TEST(EpochDriver, EpochFinishedFromOutsideEqualsOneRunInside) {
  const std::string inside = TempDir("inside"), outside = TempDir("outside");
  ScriptedObjective a(kLosses), b(kLosses);
  Nnet<BaseFloat> na = MakeNnet(), nb = MakeNnet();
  RunEpochs(NewbobOpts(inside), &a, &na);
  // One driver per epoch, as a script's steps run it: the jobs train from
  // the state's model at the state's rate.
  for (;;) {
    EpochDriver step(NewbobOpts(outside), &b);
    Nnet<BaseFloat> current = MakeNnet();
    step.Begin(&current);
    if (step.Done()) break;
    Nnet<BaseFloat> trained(current);
    EpochStats tr =
        b.Train(step.State().iter + 1, step.State().learn_rate, 0, &trained);
    step.FinishEpoch(CombineEpochStats({tr, tr}), &trained, &current);
  }
  EXPECT_EQ(a.learn_rates, b.learn_rates);
  EXPECT_EQ(CurveStatus(inside), CurveStatus(outside));
  Nnet<BaseFloat> best;
  best.Read(outside + "/nnet.iter4");
  EXPECT_EQ(EpochsIn(best), EpochsIn(na));
}

TEST(EpochDriver, ConstantScheduleKeepsEveryEpoch) {
  const std::string dir = TempDir("constant");
  EpochDriverOptions opts = NewbobOpts(dir);
  opts.schedule = LearnRateSchedule::kConstant;
  opts.newbob.max_iters = 3;
  ScriptedObjective obj({5, 6, 7, 8});  // worse every epoch
  Nnet<BaseFloat> nnet = MakeNnet();
  RunEpochs(opts, &obj, &nnet);
  EXPECT_EQ(obj.learn_rates, (std::vector<double>{0.8, 0.8, 0.8}));
  EXPECT_EQ(EpochsIn(nnet), 3.0f);
  EXPECT_EQ(CurveStatus(dir), (std::vector<std::string>{"initial", "trained",
                                                        "trained", "trained"}));
  NewbobState st;
  st.Read(dir + "/state");
  EXPECT_EQ(st.best_model, "nnet.iter3");
  EXPECT_DOUBLE_EQ(st.loss, 8);
}

TEST(EpochDriver, DivergedEpochWithoutHeldOutStopsTheRun) {
  ScriptedObjective obj({}, false);
  obj.train_loss = std::numeric_limits<double>::quiet_NaN();
  Nnet<BaseFloat> nnet = MakeNnet();
  EXPECT_THROW(RunEpochs(NewbobOpts(""), &obj, &nnet), std::exception);
  EXPECT_EQ(EpochsIn(nnet), 0.0f);
}

// Without a held-out set an exploding (finite) training loss, or a model
// with a NaN parameter, stops the run too (nnet-regress --learn-rate=1000
// used to write a model whose training MAE had grown 5000 times).
TEST(EpochDriver, ExplodingLossOrNanParametersWithoutHeldOutStopTheRun) {
  ScriptedObjective slow({}, false);
  slow.train_losses = {0.2, 0.3, 150.0};  // at most 1000x: a bad run, kept
  Nnet<BaseFloat> a = MakeNnet();
  EpochDriverOptions opts = NewbobOpts("");
  opts.newbob.max_iters = 3;
  RunEpochs(opts, &slow, &a);
  EXPECT_EQ(EpochsIn(a), 3.0f);
  ScriptedObjective exploding({}, false);
  exploding.train_losses = {0.2, 1042.0, 7.8e29};
  Nnet<BaseFloat> b = MakeNnet();
  try {
    RunEpochs(opts, &exploding, &b);
    ADD_FAILURE() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("Epoch 2 diverged: the training loss "
                                         "is 1042, more than 1000 times the "
                                         "first epoch's (0.2)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(EpochsIn(b), 1.0f);
  ScriptedObjective nan_params({}, false);
  nan_params.nan_param_iter = 2;
  Nnet<BaseFloat> c = MakeNnet();
  try {
    RunEpochs(opts, &nan_params, &c);
    ADD_FAILURE() << "no error";
  } catch (const Error &e) {
    EXPECT_NE(std::string(e.what()).find("Epoch 2 diverged: the trained "
                                         "parameters contain NaN"),
              std::string::npos)
        << e.what();
  }
}

TEST(EpochStats, ReportRoundTripsAndCombinesByFrames) {
  const std::string file = TempDir("report");
  EpochStats a, b;
  a.loss = a.objective = 1.0 / 3;
  a.accuracy = 40;
  a.frames = 100;
  a.seconds = 2;
  a.Write(file);
  b.Read(file);
  EXPECT_EQ(b.loss, a.loss);
  EXPECT_EQ(b.frames, 100);
  b.loss = b.objective = 2;
  b.accuracy = 70;
  b.frames = 300;
  b.seconds = 3;
  EpochStats c = CombineEpochStats({a, b});
  EXPECT_NEAR(c.loss, (100.0 / 3 + 600) / 400, 1e-12);
  EXPECT_NEAR(c.accuracy, 62.5, 1e-12);
  EXPECT_EQ(c.frames, 400);
  EXPECT_EQ(c.seconds, 3);
  b.accuracy = -1;  // one part without accuracy: none
  EXPECT_LT(CombineEpochStats({a, b}).accuracy, 0);
  EXPECT_THROW(CombineEpochStats({}), std::exception);
  std::remove(file.c_str());
}

}  // namespace
}  // namespace lipkit
