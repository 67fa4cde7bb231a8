// hmm/transition-model-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/transition-model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "base/log.h"
#include "util/io-funcs.h"

namespace lipkit {
namespace {

TransitionModel MakeModel() {
  // Phones 1..3 are 3-state, phone 4 is 5-state silence.
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {4});
  std::vector<int32> num_classes(5, 0);
  for (int32 p = 1; p <= 4; ++p) num_classes[p] = topo.NumPdfClasses(p);
  ContextDependency ctx =
      MonophoneContextDependency({{1}, {2}, {3}, {4}}, num_classes);
  return TransitionModel(ctx, topo);
}

TEST(TransitionModel, TriphoneTreeGivesEveryContextsPdf) {
  // Phones 1..3; a width-3 tree whose centre-state pdf of phone 2 depends
  // on whether the right neighbour is phone 1; every other (phone, class)
  // has its own pdf.  Pdf numbering: phone p class c -> 3(p-1)+c, and the
  // extra pdf 9 for phone 2, class 1 before phone 1.
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {});
  std::vector<std::unique_ptr<EventMap>> by_phone;
  by_phone.push_back(nullptr);  // phone 0
  for (int32 p = 1; p <= 3; ++p) {
    std::vector<std::unique_ptr<EventMap>> by_class;
    for (int32 c = 0; c < 3; ++c) {
      if (p == 2 && c == 1)
        by_class.push_back(EventMap::Split(2, {1}, EventMap::Constant(9),
                                           EventMap::Constant(4)));
      else
        by_class.push_back(EventMap::Constant(3 * (p - 1) + c));
    }
    by_phone.push_back(EventMap::Table(kPdfClass, std::move(by_class)));
  }
  ContextDependency ctx(3, 1, EventMap::Table(1, std::move(by_phone)));
  TransitionModel tm(ctx, topo);
  EXPECT_EQ(tm.NumPdfs(), 10);
  EXPECT_EQ(tm.NumTransitionStates(), 10);
  EXPECT_GT(tm.TupleToTransitionState(2, 1, 9), 0);
  EXPECT_GT(tm.TupleToTransitionState(2, 1, 4), 0);
  EXPECT_EQ(tm.TupleToTransitionState(2, 0, 9), -1);
  // A round trip keeps the tuples.
  std::ostringstream os;
  tm.Write(os, true);
  std::istringstream is(os.str());
  TransitionModel tm2;
  tm2.Read(is, true);
  EXPECT_TRUE(tm.Compatible(tm2));
}

TEST(HmmTopology, TextAndBinaryRoundTrip) {
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {4});
  for (bool binary : {false, true}) {
    std::ostringstream os;
    topo.Write(os, binary);
    std::istringstream is(os.str());
    HmmTopology topo2;
    topo2.Read(is, binary);
    EXPECT_TRUE(topo == topo2) << "binary=" << binary;
  }
}

TEST(HmmTopology, ReadsKaldiTopoText) {
  const char *text =
      "<Topology>\n<TopologyEntry>\n<ForPhones>\n2 3\n</ForPhones>\n"
      "<State> 0 <PdfClass> 0 <Transition> 0 0.75 <Transition> 1 0.25 </State>\n"
      "<State> 1 <PdfClass> 1 <Transition> 1 0.75 <Transition> 2 0.25 </State>\n"
      "<State> 2 <PdfClass> 2 <Transition> 2 0.75 <Transition> 3 0.25 </State>\n"
      "<State> 3 </State>\n</TopologyEntry>\n</Topology>\n";
  std::istringstream is(text);
  HmmTopology topo;
  topo.Read(is, false);
  EXPECT_EQ(topo.GetPhones(), (std::vector<int32>{2, 3}));
  EXPECT_EQ(topo.NumPdfClasses(2), 3);
  EXPECT_EQ(topo.MinLength(3), 3);
  EXPECT_FALSE(topo.IsPhone(1));
}

TEST(HmmTopology, RejectsUnreachableFinal) {
  const char *text =
      "<Topology>\n<TopologyEntry>\n<ForPhones> 1 </ForPhones>\n"
      "<State> 0 <PdfClass> 0 <Transition> 0 1.0 </State>\n"
      "<State> 1 </State>\n</TopologyEntry>\n</Topology>\n";
  std::istringstream is(text);
  HmmTopology topo;
  EXPECT_THROW(topo.Read(is, false), Error);
}

TEST(HmmTopology, SilenceMinLength) {
  HmmTopology topo = MakeStandardTopology({1}, {2});
  EXPECT_EQ(topo.MinLength(1), 3);
  EXPECT_EQ(topo.MinLength(2), 3);  // 0 -> 3 -> 4 -> final
  EXPECT_EQ(topo.NumPdfClasses(2), 5);
}

TEST(TransitionModel, KaldiNumbering) {
  TransitionModel tm = MakeModel();
  // 3 phones x 3 states x 2 transitions, silence 4 + 4 + 4 + 4 + 2.
  EXPECT_EQ(tm.NumTransitionStates(), 3 * 3 + 5);
  EXPECT_EQ(tm.NumTransitionIds(), 3 * 3 * 2 + 18);
  EXPECT_EQ(tm.NumPdfs(), 9 + 5);
  // Transition-state 1 = (phone 1, state 0, pdf 0); its ids 1 (self-loop)
  // and 2 (to state 1).
  EXPECT_EQ(tm.TransitionIdToPhone(1), 1);
  EXPECT_EQ(tm.TransitionIdToHmmState(1), 0);
  EXPECT_TRUE(tm.IsSelfLoop(1));
  EXPECT_FALSE(tm.IsSelfLoop(2));
  EXPECT_EQ(tm.TransitionIdToDestState(2), 1);
  EXPECT_EQ(tm.TransitionIdToPdf(3), 1);
  EXPECT_TRUE(tm.IsFinal(6));
  EXPECT_FALSE(tm.IsFinal(5));
  // Phone 2 starts at tid 7 with pdf 3.
  EXPECT_EQ(tm.TransitionIdToPhone(7), 2);
  EXPECT_EQ(tm.TransitionIdToPdf(7), 3);
  // Silence (phone 4) state 0 has 4 transitions starting at tid 19.
  EXPECT_EQ(tm.TransitionIdToPhone(19), 4);
  EXPECT_EQ(tm.NumTransitionIndices(tm.TransitionIdToTransitionState(19)), 4);
  EXPECT_NEAR(std::exp(tm.GetTransitionLogProb(1)), 0.75, 1e-6);
  EXPECT_NEAR(std::exp(tm.GetTransitionLogProbIgnoringSelfLoops(2)), 1.0, 1e-6);
  EXPECT_EQ(tm.TupleToTransitionState(2, 1, 4), 5);
}

TEST(TransitionModel, RoundTripAndMleUpdate) {
  TransitionModel tm = MakeModel();
  VectorD stats = VectorD::Zero(tm.NumTransitionIds() + 1);
  stats[1] = 90;
  stats[2] = 10;
  double impr, count;
  MleTransitionUpdateConfig cfg;
  tm.MleUpdate(stats, cfg, &impr, &count);
  EXPECT_NEAR(std::exp(tm.GetTransitionLogProb(1)), 0.9, 1e-6);
  EXPECT_NEAR(count, 100.0, 1e-9);
  EXPECT_GT(impr, 0.0);
  for (bool binary : {false, true}) {
    std::ostringstream os;
    tm.Write(os, binary);
    std::istringstream is(os.str());
    TransitionModel tm2;
    tm2.Read(is, binary);
    EXPECT_TRUE(tm.Compatible(tm2));
    for (int32 tid = 1; tid <= tm.NumTransitionIds(); ++tid)
      // Text keeps 7 significant digits, as Kaldi writes it.
      EXPECT_NEAR(tm.GetTransitionLogProb(tid), tm2.GetTransitionLogProb(tid),
                  binary ? 0.0 : 1e-5);
  }
}

TEST(SilencePdfs, FlagsThePdfsOfSilencePhonesOnly) {
  TransitionModel tm = MakeModel();  // pdfs 0..8: phones 1..3; 9..13: phone 4
  int32 shared = -1;
  std::vector<bool> sil = SilencePdfs(tm, {4}, &shared);
  ASSERT_EQ(sil.size(), 14u);
  for (int32 p = 0; p < 14; p++) EXPECT_EQ(sil[p], p >= 9) << p;
  EXPECT_EQ(shared, 0);
  sil = SilencePdfs(tm, {2, 4});
  for (int32 p = 0; p < 14; p++) EXPECT_EQ(sil[p], p >= 9 || (p >= 3 && p < 6)) << p;
  // A pdf that a silence and a speech phone share counts as speech.
  HmmTopology topo = MakeStandardTopology({1, 2}, {});
  TransitionModel shared_tm(topo, {{1, 0, 0}, {1, 1, 1}, {1, 2, 2},
                                   {2, 0, 0}, {2, 1, 3}, {2, 2, 4}});
  sil = SilencePdfs(shared_tm, {1}, &shared);
  EXPECT_EQ(sil, std::vector<bool>({false, true, true, false, false}));
  EXPECT_EQ(shared, 1);
  EXPECT_THROW(SilencePdfs(tm, {7}), Error);  // not a phone of the model
}

TEST(ContextDependency, MonophoneTreeRoundTrip) {
  ContextDependency ctx =
      MonophoneContextDependency({{1}, {2, 3}}, {0, 3, 3, 5});
  int32 pdf;
  ASSERT_TRUE(ctx.Compute({1}, 2, &pdf));
  EXPECT_EQ(pdf, 2);
  ASSERT_TRUE(ctx.Compute({3}, 4, &pdf));  // shared set gets 5 classes
  EXPECT_EQ(pdf, 7);
  EXPECT_EQ(ctx.NumPdfs(), 8);
  EXPECT_FALSE(ctx.Compute({4}, 0, &pdf));
  for (bool binary : {false, true}) {
    std::ostringstream os;
    ctx.Write(os, binary);
    std::istringstream is(os.str());
    ContextDependency ctx2;
    ctx2.Read(is, binary);
    ASSERT_TRUE(ctx2.Compute({2}, 1, &pdf));
    EXPECT_EQ(pdf, 4);
  }
}

TEST(SplitToPhones, SplitsAtFinalTransitions) {
  TransitionModel tm = MakeModel();
  // Phone 1: 1 1 2 3 5 6 (states 0,0,1,1... ), then phone 2: 8 10 12.
  std::vector<int32> ali = {1, 1, 2, 4, 6, 8, 10, 12};
  std::vector<std::vector<int32>> split;
  ASSERT_TRUE(SplitToPhones(tm, ali, &split));
  ASSERT_EQ(split.size(), 2u);
  EXPECT_EQ(split[0].size(), 5u);
  EXPECT_EQ(split[1], (std::vector<int32>{8, 10, 12}));
  std::vector<int32> cut = {1, 2, 4};
  EXPECT_FALSE(SplitToPhones(tm, cut, &split));
}

}  // namespace
}  // namespace lipkit
