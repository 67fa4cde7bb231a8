// hmm/training-graph-test.cc -- context-dependent training graphs: every
// path uses the pdfs of its true phone context, monophone trees give the
// graphs they always gave.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/training-graph.h"

#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <sstream>

#include "base/log.h"
#include "hmm/triphone-test-utils.h"

namespace lipkit {
namespace {

HmmTopology MakeTopo() { return MakeTriphoneTestTopo(); }
ContextDependency MakeTriphoneTree() { return MakeTriphoneTestTree(); }

// A width-3 tree that ignores the context: the monophone tree's pdfs.
ContextDependency MakeFlatTriphoneTree() {
  int32 next = 0;
  std::vector<std::unique_ptr<EventMap>> by_phone;
  by_phone.push_back(nullptr);
  for (int32 p = 1; p <= 4; ++p) {
    std::vector<std::unique_ptr<EventMap>> by_class;
    for (int32 c = 0; c < (p == 4 ? 5 : 3); ++c)
      by_class.push_back(EventMap::Constant(next++));
    by_phone.push_back(EventMap::Table(kPdfClass, std::move(by_class)));
  }
  return ContextDependency(3, 1, EventMap::Table(1, std::move(by_phone)));
}

// One phone instance on a path through the graph: its phone and the
// (hmm-state, pdf) of every node it can visit.
struct PhoneVisit {
  int32 phone;
  std::set<std::pair<int32, int32>> states;
};

// Every phone-level path of the graph: from an entry node, the nodes
// reachable by arcs inside the phone form one phone instance; arcs into
// the phone's final state lead to the next instance or to the end.
void PhonePaths(const TransitionModel &tm, const AlignGraph &g,
                std::vector<std::vector<PhoneVisit>> *paths) {
  std::vector<PhoneVisit> cur;
  std::function<void(int32)> visit = [&](int32 entry) {
    PhoneVisit v;
    v.phone = -1;
    std::set<int32> inside{entry}, exits;
    std::vector<int32> stack{entry};
    bool to_final = false;
    while (!stack.empty()) {
      int32 n = stack.back();
      stack.pop_back();
      for (const AlignGraph::Arc &a : g.arcs[n]) {
        int32 phone = tm.TransitionIdToPhone(a.tid);
        EXPECT_TRUE(v.phone == -1 || v.phone == phone);
        v.phone = phone;
        EXPECT_EQ(tm.TransitionIdToPdf(a.tid), g.pdfs[g.node_col[n]]);
        v.states.insert({tm.TransitionIdToHmmState(a.tid),
                         g.pdfs[g.node_col[n]]});
        if (tm.IsFinal(a.tid)) {
          if (a.dest == AlignGraph::kFinal)
            to_final = true;
          else
            exits.insert(a.dest);
        } else if (inside.insert(a.dest).second) {
          stack.push_back(a.dest);
        }
      }
    }
    cur.push_back(v);
    if (to_final) paths->push_back(cur);
    for (int32 e : exits) visit(e);
    cur.pop_back();
  };
  for (const auto &s : g.start) visit(s.first);
}

std::vector<int32> Phones(const std::vector<PhoneVisit> &path) {
  std::vector<int32> p;
  for (const PhoneVisit &v : path) p.push_back(v.phone);
  return p;
}

Lexicon TwoWordLexicon() {
  // Word 10: phone 1, or 3 2; word 11: phone 2, or 3 1.
  Lexicon lex;
  lex.AddPronunciation(10, {1});
  lex.AddPronunciation(10, {3, 2});
  lex.AddPronunciation(11, {2});
  lex.AddPronunciation(11, {3, 1});
  return lex;
}

TEST(BuildTrainingGraph, EveryPathUsesItsTriphoneContextsPdfs) {
  HmmTopology topo = MakeTopo();
  ContextDependency tree = MakeTriphoneTree();
  TransitionModel tm(tree, topo);
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  AlignGraph g;
  std::string err;
  ASSERT_TRUE(BuildTrainingGraph(tm, &tree, TwoWordLexicon(), {10, 11}, opts,
                                 &g, &err))
      << err;
  std::vector<std::vector<PhoneVisit>> paths;
  PhonePaths(tm, g, &paths);
  // Every phone sequence the transcript allows appears exactly once: two
  // pronunciations per word, silence or not at the three word boundaries.
  std::set<std::vector<int32>> want, got;
  for (const auto &w1 : std::vector<std::vector<int32>>{{1}, {3, 2}})
    for (const auto &w2 : std::vector<std::vector<int32>>{{2}, {3, 1}})
      for (int32 sil = 0; sil < 8; ++sil) {
        std::vector<int32> p;
        if (sil & 1) p.push_back(4);
        p.insert(p.end(), w1.begin(), w1.end());
        if (sil & 2) p.push_back(4);
        p.insert(p.end(), w2.begin(), w2.end());
        if (sil & 4) p.push_back(4);
        want.insert(p);
      }
  for (const auto &path : paths) got.insert(Phones(path));
  EXPECT_EQ(got, want);
  EXPECT_EQ(paths.size(), want.size());  // no phone sequence twice
  // Each instance's states have the pdf of the instance's true context.
  int64 checked = 0;
  for (const auto &path : paths)
    for (size_t i = 0; i < path.size(); ++i) {
      int32 left = i > 0 ? path[i - 1].phone : 0;
      int32 right = i + 1 < path.size() ? path[i + 1].phone : 0;
      int32 phone = path[i].phone;
      const auto &entry = topo.TopologyForPhone(phone);
      EXPECT_EQ(path[i].states.size(), entry.size() - 1);
      for (const auto &sp : path[i].states) {
        int32 pdf;
        ASSERT_TRUE(tree.Compute({left, phone, right},
                                 entry[sp.first].pdf_class, &pdf));
        EXPECT_EQ(sp.second, pdf) << "phone " << phone << " state "
                                  << sp.first << " in (" << left << ","
                                  << right << ")";
        ++checked;
      }
    }
  EXPECT_GT(checked, 300);
  // Contexts that give the same pdfs share nodes: fewer copies than one
  // per (left, right) pair.  Phone arcs: 4 silences, 1+2 and 1+2 phones;
  // the full expansion would be far larger than this graph.
  EXPECT_LT(g.NumNodes(), 60);
}

TEST(BuildTrainingGraph, ContextFreeTreesGiveTheMonophoneGraph) {
  HmmTopology topo = MakeTopo();
  std::vector<int32> num_classes(5, 0);
  for (int32 p = 1; p <= 4; ++p) num_classes[p] = topo.NumPdfClasses(p);
  ContextDependency mono =
      MonophoneContextDependency({{1}, {2}, {3}, {4}}, num_classes);
  ContextDependency flat = MakeFlatTriphoneTree();
  TransitionModel tm(mono, topo), tm_flat(flat, topo);
  ASSERT_TRUE(tm.Compatible(tm_flat));
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  opts.sil_prob = 0.3f;
  AlignGraph a, b, c;
  std::string err;
  ASSERT_TRUE(BuildTrainingGraph(tm, TwoWordLexicon(), {10, 11, 10}, opts, &a, &err));
  ASSERT_TRUE(BuildTrainingGraph(tm, &mono, TwoWordLexicon(), {10, 11, 10}, opts, &b, &err));
  ASSERT_TRUE(BuildTrainingGraph(tm, &flat, TwoWordLexicon(), {10, 11, 10}, opts, &c, &err));
  for (const AlignGraph *x : {&b, &c}) {
    EXPECT_EQ(x->node_col, a.node_col);
    EXPECT_EQ(x->pdfs, a.pdfs);
    EXPECT_EQ(x->start, a.start);
    ASSERT_EQ(x->arcs.size(), a.arcs.size());
    for (size_t n = 0; n < a.arcs.size(); ++n) {
      ASSERT_EQ(x->arcs[n].size(), a.arcs[n].size());
      for (size_t k = 0; k < a.arcs[n].size(); ++k) {
        EXPECT_EQ(x->arcs[n][k].dest, a.arcs[n][k].dest);
        EXPECT_EQ(x->arcs[n][k].tid, a.arcs[n][k].tid);
        EXPECT_EQ(x->arcs[n][k].weight, a.arcs[n][k].weight);  // bit-identical
      }
    }
  }
}

TEST(BuildTrainingGraph, TreeWithoutAnswerFails) {
  HmmTopology topo = MakeTopo();
  ContextDependency tree = MakeTriphoneTree();
  TransitionModel tm(tree, topo);
  // A tree that knows only phones 1..3 (no silence).
  std::vector<std::unique_ptr<EventMap>> by_phone(4);
  for (int32 p = 1; p <= 3; ++p) by_phone[p] = EventMap::Constant(p);
  ContextDependency partial(3, 1, EventMap::Table(1, std::move(by_phone)));
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  AlignGraph g;
  std::string err;
  EXPECT_FALSE(BuildTrainingGraph(tm, &partial, TwoWordLexicon(), {10}, opts, &g, &err));
  EXPECT_NE(err.find("phone 4"), std::string::npos) << err;
  // Wider context than one phone a side is refused.
  std::vector<std::unique_ptr<EventMap>> t2;
  ContextDependency wide(3, 0, EventMap::Constant(0));
  EXPECT_THROW(ContextStateLookup(tm, &wide), Error);
}

TEST(EqualAlign, UsesTheTreeInContext) {
  HmmTopology topo = MakeTopo();
  ContextDependency tree = MakeTriphoneTree();
  TransitionModel tm(tree, topo);
  Lexicon lex;
  lex.AddPronunciation(10, {3, 1, 2});
  std::vector<int32> ali;
  std::string err;
  ASSERT_TRUE(EqualAlign(tm, &tree, lex, {10}, 40, 4, &ali, &err)) << err;
  std::vector<std::vector<int32>> split;
  ASSERT_TRUE(SplitToPhones(tm, ali, &split));
  std::vector<int32> phones = {4, 3, 1, 2, 4};
  ASSERT_EQ(split.size(), phones.size());
  for (size_t i = 0; i < split.size(); ++i)
    for (int32 tid : split[i]) {
      int32 left = i ? phones[i - 1] : 0, right = i + 1 < phones.size() ? phones[i + 1] : 0;
      int32 pdf;
      ASSERT_TRUE(tree.Compute({left, phones[i], right},
                               topo.TopologyForPhone(phones[i])
                                   [tm.TransitionIdToHmmState(tid)].pdf_class,
                               &pdf));
      EXPECT_EQ(tm.TransitionIdToPdf(tid), pdf);
    }
}

}  // namespace
}  // namespace lipkit

namespace lipkit {
namespace {

TEST(AlignGraph, WriteReadAndTransitionWeightsAtAlignmentTime) {
  HmmTopology topo = MakeTriphoneTestTopo();
  ContextDependency tree = MakeTriphoneTestTree();
  TransitionModel tm(tree, topo);
  Lexicon lex;
  lex.AddPronunciation(10, {1});
  lex.AddPronunciation(10, {3, 2});
  lex.AddPronunciation(11, {2});
  TrainingGraphOptions opts;
  opts.optional_silence = 4;
  opts.transition_scale = 1.0f;
  opts.self_loop_scale = 0.1f;
  AlignGraph direct, compiled;
  std::string err;
  ASSERT_TRUE(BuildTrainingGraph(tm, &tree, lex, {10, 11}, opts, &direct, &err));
  TrainingGraphOptions zero = opts;
  zero.transition_scale = zero.self_loop_scale = 0.0f;
  ASSERT_TRUE(BuildTrainingGraph(tm, &tree, lex, {10, 11}, zero, &compiled, &err));
  for (bool binary : {true, false}) {
    std::ostringstream os;
    WriteAlignGraph(os, binary, compiled);
    std::istringstream is(os.str());
    AlignGraph g;
    ReadAlignGraph(is, binary, &g);
    EXPECT_EQ(g.pdfs, compiled.pdfs);
    EXPECT_EQ(g.node_col, compiled.node_col);
    ASSERT_EQ(g.arcs.size(), compiled.arcs.size());
    ASSERT_TRUE(CheckAlignGraph(g, tm, tm.NumPdfs(), &err)) << err;
    // Adding the transition weights afterwards gives the directly built
    // graph's weights: exactly for self-loops and arcs inside phones,
    // within 1e-6 elsewhere (float sums in another order; text keeps 7
    // significant digits).
    AddTransitionWeights(tm, 1.0f, 0.1f, &g);
    for (size_t n = 0; n < g.arcs.size(); ++n) {
      ASSERT_EQ(g.arcs[n].size(), direct.arcs[n].size());
      for (size_t k = 0; k < g.arcs[n].size(); ++k) {
        EXPECT_EQ(g.arcs[n][k].dest, direct.arcs[n][k].dest);
        EXPECT_EQ(g.arcs[n][k].tid, direct.arcs[n][k].tid);
        EXPECT_NEAR(g.arcs[n][k].weight, direct.arcs[n][k].weight, 1e-6);
      }
    }
    ASSERT_EQ(g.start.size(), direct.start.size());
    for (size_t k = 0; k < g.start.size(); ++k)
      EXPECT_NEAR(g.start[k].second, direct.start[k].second, 1e-6);
  }
  // A graph for another model is refused.
  std::vector<int32> num_classes(5, 0);
  for (int32 p = 1; p <= 4; ++p) num_classes[p] = topo.NumPdfClasses(p);
  TransitionModel mono(MonophoneContextDependency({{1}, {2}, {3}, {4}}, num_classes), topo);
  EXPECT_FALSE(CheckAlignGraph(compiled, mono, mono.NumPdfs(), &err));
  // Truncated input throws.
  std::ostringstream os;
  WriteAlignGraph(os, true, compiled);
  std::istringstream cut(os.str().substr(0, os.str().size() / 2));
  AlignGraph g;
  EXPECT_THROW(ReadAlignGraph(cut, true, &g), Error);
}

}  // namespace
}  // namespace lipkit
