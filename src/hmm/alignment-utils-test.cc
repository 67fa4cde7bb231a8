// hmm/alignment-utils-test.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/alignment-utils.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace lipkit {
namespace {

std::vector<int32> Iota(int32 n) {
  std::vector<int32> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(ResampleAlignment, RoundNumbers) {
  std::vector<int32> out;
  ResampleAlignment(Iota(10), 100, 50, &out);
  EXPECT_EQ(out, (std::vector<int32>{1, 3, 5, 7, 9}));
  ResampleAlignment(Iota(4), 100, 200, &out);
  EXPECT_EQ(out, (std::vector<int32>{0, 0, 1, 1, 2, 2, 3, 3}));
  ResampleAlignment(Iota(7), 100, 100, &out);
  EXPECT_EQ(out, Iota(7));
  // 100 -> 60: centres at 1/120, 3/120, ... s fall in frames 0 2 4 5 7 9.
  ResampleAlignment(Iota(10), 100, 60, &out);
  EXPECT_EQ(out, (std::vector<int32>{0, 2, 4, 5, 7, 9}));
  // One second is 100 frames in, 60 out.
  EXPECT_EQ(ResampledLength(100, 100, 60), 60);
  EXPECT_EQ(ResampledLength(1, 100, 60), 1);
  EXPECT_EQ(ResampledLength(0, 100, 60), 0);
  ResampleAlignment({}, 100, 60, &out);
  EXPECT_TRUE(out.empty());
}

// Checks the defining property with exact integer arithmetic: output frame
// j's centre (2j+1)/(2 out) lies in input frame out[j], and the number of
// output frames is the number of centres before the end of the input.
void CheckExact(int32 T, int64 in, int64 out_rate) {
  std::vector<int32> out;
  ResampleAlignment(Iota(T), in, out_rate, &out);
  for (size_t j = 0; j < out.size(); ++j) {
    int64 i = out[j], c = (2 * static_cast<int64>(j) + 1) * in;  // centre * 2 in out
    ASSERT_LE(2 * out_rate * i, c) << "j " << j;
    ASSERT_LT(c, 2 * out_rate * (i + 1)) << "j " << j;
  }
  int64 n = static_cast<int64>(out.size());
  EXPECT_LT((2 * (n - 1) + 1) * in, 2 * out_rate * static_cast<int64>(T));
  EXPECT_GE((2 * n + 1) * in, 2 * out_rate * static_cast<int64>(T));
}

TEST(ResampleAlignment, LongUtterances) {
  CheckExact(360000, 100, 60);  // one hour
  CheckExact(360001, 100, 60);
  CheckExact(123457, 100, 30);
  CheckExact(100003, 60, 100);
  std::vector<int32> out;
  ResampleAlignment(Iota(360000), 100, 60, &out);
  EXPECT_EQ(out.size(), 216000u);
  EXPECT_EQ(out.back(), 359999);
}

TEST(ResampleAlignment, NonIntegerRate) {
  // 59.94 fps (NTSC) from 100 fps over 10 minutes, against long double.
  const int32 T = 60000;
  std::vector<int32> out;
  ResampleAlignment(Iota(T), 100.0, 59.94, &out);
  EXPECT_EQ(out.size(), 35964u);
  for (size_t j = 0; j < out.size(); ++j) {
    long double c = (j + 0.5L) / 59.94L;
    ASSERT_LE(out[j] / 100.0L, c + 1e-12L);
    ASSERT_GT((out[j] + 1) / 100.0L, c - 1e-12L);
  }
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

// Phones 1..3 (3 states) and silence 4 (5 states); a width-3 tree in which
// class 0 of phones 1..3 depends on the left phone being silence and
// class 2 on the right phone being phone 2; silence is context-independent.
ContextDependency ConvertTestTree() {
  int32 next = 0;
  std::vector<std::unique_ptr<EventMap>> by_phone;
  by_phone.push_back(nullptr);
  for (int32 p = 1; p <= 3; ++p) {
    std::vector<std::unique_ptr<EventMap>> by_class;
    auto a = EventMap::Constant(next++);
    auto b = EventMap::Constant(next++);
    by_class.push_back(EventMap::Split(0, {4}, std::move(a), std::move(b)));
    by_class.push_back(EventMap::Constant(next++));
    a = EventMap::Constant(next++);
    b = EventMap::Constant(next++);
    by_class.push_back(EventMap::Split(2, {2}, std::move(a), std::move(b)));
    by_phone.push_back(EventMap::Table(kPdfClass, std::move(by_class)));
  }
  std::vector<std::unique_ptr<EventMap>> sil;
  for (int32 c = 0; c < 5; ++c) sil.push_back(EventMap::Constant(next++));
  by_phone.push_back(EventMap::Table(kPdfClass, std::move(sil)));
  return ContextDependency(3, 1, EventMap::Table(1, std::move(by_phone)));
}

TEST(ConvertAlignment, MonophoneToTriphoneKeepsPhonesAndStates) {
  HmmTopology topo = MakeStandardTopology({1, 2, 3}, {4});
  std::vector<int32> num_classes(5, 0);
  for (int32 p = 1; p <= 4; ++p) num_classes[p] = topo.NumPdfClasses(p);
  ContextDependency mono =
      MonophoneContextDependency({{1}, {2}, {3}, {4}}, num_classes);
  ContextDependency tri = ConvertTestTree();
  TransitionModel mono_tm(mono, topo), tri_tm(tri, topo);
  // A monophone alignment: silence, 1 2 3 2 1, silence; each state 1-3
  // frames, silence through states 0 3 1 2 4.
  std::vector<int32> phones = {4, 1, 2, 3, 2, 1, 4};
  std::vector<int32> ali;
  std::mt19937 rng(3);
  for (int32 phone : phones) {
    std::vector<int32> states =
        phone == 4 ? std::vector<int32>{0, 3, 1, 2, 4} : std::vector<int32>{0, 1, 2};
    for (size_t k = 0; k < states.size(); ++k) {
      int32 ts = mono_tm.TupleToTransitionState(
          phone, states[k], [&] {
            int32 pdf;
            mono.Compute({phone}, topo.TopologyForPhone(phone)[states[k]].pdf_class, &pdf);
            return pdf;
          }());
      ASSERT_GT(ts, 0);
      int32 next = k + 1 < states.size() ? states[k + 1] : static_cast<int32>(topo.TopologyForPhone(phone).size()) - 1;
      int32 self = mono_tm.SelfLoopOf(ts), fwd = 0;
      for (int32 i = 0; i < mono_tm.NumTransitionIndices(ts); ++i) {
        int32 tid = mono_tm.PairToTransitionId(ts, i);
        if (mono_tm.TransitionIdToDestState(tid) == next) fwd = tid;
      }
      ASSERT_GT(fwd, 0);
      int32 len = 1 + static_cast<int32>(rng() % 3);
      for (int32 t = 1; t < len; ++t) ali.push_back(self);
      ali.push_back(fwd);
    }
  }
  std::vector<int32> tri_ali, back;
  std::string err;
  ASSERT_TRUE(ConvertAlignment(mono_tm, tri_tm, tri, ali, &tri_ali, &err)) << err;
  ASSERT_EQ(tri_ali.size(), ali.size());
  std::vector<std::pair<int32, int32>> pl_mono, pl_tri;
  ASSERT_TRUE(AlignmentToPhones(mono_tm, ali, &pl_mono));
  ASSERT_TRUE(AlignmentToPhones(tri_tm, tri_ali, &pl_tri));
  EXPECT_EQ(pl_mono, pl_tri);
  // Per frame: same phone, hmm-state, transition index; pdf from the tree.
  size_t t = 0;
  for (size_t i = 0; i < pl_tri.size(); ++i) {
    int32 left = i ? phones[i - 1] : 0, right = i + 1 < phones.size() ? phones[i + 1] : 0;
    for (int32 f = 0; f < pl_tri[i].second; ++f, ++t) {
      int32 a = ali[t], b = tri_ali[t];
      EXPECT_EQ(mono_tm.TransitionIdToHmmState(a), tri_tm.TransitionIdToHmmState(b));
      EXPECT_EQ(mono_tm.TransitionIdToTransitionIndex(a),
                tri_tm.TransitionIdToTransitionIndex(b));
      EXPECT_EQ(mono_tm.IsSelfLoop(a), tri_tm.IsSelfLoop(b));
      int32 pdf;
      ASSERT_TRUE(tri.Compute({left, phones[i], right},
                              topo.TopologyForPhone(phones[i])
                                  [tri_tm.TransitionIdToHmmState(b)].pdf_class,
                              &pdf));
      EXPECT_EQ(tri_tm.TransitionIdToPdf(b), pdf) << "frame " << t;
    }
  }
  // Phone 1 after silence and before phone 2 differs from its monophone
  // numbering: the conversion really changed pdfs.
  EXPECT_NE(ali, tri_ali);
  // And back again.
  ASSERT_TRUE(ConvertAlignment(tri_tm, mono_tm, mono, tri_ali, &back, &err)) << err;
  EXPECT_EQ(back, ali);
  // Bad input: a truncated alignment (mid-phone) and an out-of-range id.
  std::vector<int32> cut(ali.begin(), ali.end() - 1);
  EXPECT_FALSE(ConvertAlignment(mono_tm, tri_tm, tri, cut, &tri_ali, &err));
  EXPECT_NE(err.find("whole phones"), std::string::npos) << err;
  std::vector<int32> bad = ali;
  bad[4] = mono_tm.NumTransitionIds() + 1;
  EXPECT_FALSE(ConvertAlignment(mono_tm, tri_tm, tri, bad, &tri_ali, &err));
  EXPECT_NE(err.find("frame 4"), std::string::npos) << err;
}

TEST(SameTopologyStructure, NamesTheDifference) {
  HmmTopology a = MakeStandardTopology({1, 2, 3}, {4});
  HmmTopology b = MakeStandardTopology({1, 2, 3, 4}, {});
  HmmTopology c = MakeStandardTopology({1, 2}, {4});
  std::string why;
  EXPECT_TRUE(SameTopologyStructure(a, a, &why));
  EXPECT_FALSE(SameTopologyStructure(a, b, &why));
  EXPECT_NE(why.find("phone 4"), std::string::npos) << why;
  EXPECT_FALSE(SameTopologyStructure(a, c, &why));
  EXPECT_NE(why.find("phone sets"), std::string::npos) << why;
}

}  // namespace
}  // namespace lipkit
