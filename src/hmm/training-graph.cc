// hmm/training-graph.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/training-graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_map>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/kaldi-holder.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void Lexicon::Read(const std::string &rxfilename) {
  Input in(rxfilename);
  std::string line;
  int32 line_no = 0;
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<std::string> fields;
    SplitStringToVector(line, " \t\r", true, &fields);
    if (fields.empty()) continue;
    std::vector<int32> ids(fields.size());
    for (size_t i = 0; i < fields.size(); ++i)
      if (!ConvertStringToInteger(fields[i], &ids[i]) || ids[i] < 0)
        LK_ERR << "Lexicon " << PrintableRxfilename(rxfilename) << " line "
               << line_no << ": expected non-negative integers "
               << "(<word-id> <word-id> <phone-id> ...), got '" << line << "'";
    if (ids.size() < 2 || ids[0] != ids[1])
      LK_ERR << "Lexicon " << PrintableRxfilename(rxfilename) << " line "
             << line_no << ": expected align_lexicon.int format "
             << "(<word-id> <word-id> <phone-id> ...), got '" << line << "'";
    if (ids[0] == 0) continue;  // Kaldi's "<eps> <eps> SIL" entry
    for (size_t i = 2; i < ids.size(); ++i)
      if (ids[i] == 0)
        LK_ERR << "Lexicon " << PrintableRxfilename(rxfilename) << " line "
               << line_no << ": phone id 0 (epsilon) in a pronunciation";
    AddPronunciation(ids[0], std::vector<int32>(ids.begin() + 2, ids.end()));
  }
  if (prons_.empty())
    LK_ERR << "Lexicon " << PrintableRxfilename(rxfilename) << " is empty";
}

void Lexicon::AddPronunciation(int32 word, const std::vector<int32> &phones) {
  auto &v = prons_[word];
  if (std::find(v.begin(), v.end(), phones) == v.end()) v.push_back(phones);
}

const std::vector<std::vector<int32>> *Lexicon::Pronunciations(
    int32 word) const {
  auto it = prons_.find(word);
  return it == prons_.end() ? nullptr : &it->second;
}

void TrainingGraphOptions::Register(OptionsItf *opts) {
  opts->Register("transition-scale", &transition_scale,
                 "Scale on transition log-probabilities (not self-loops)");
  opts->Register("self-loop-scale", &self_loop_scale,
                 "Scale on self-loop log-probabilities (and on the "
                 "corresponding log(1 - p(self-loop)) of other transitions)");
  opts->Register("optional-silence", &optional_silence,
                 "Phone id of the optional silence between words (e.g. from "
                 "lang/phones/optional_silence.int); 0 for none");
  opts->Register("sil-prob", &sil_prob,
                 "Probability of the optional silence before, between and "
                 "after words");
}

void TrainingGraphOptions::Validate() const {
  if (!(sil_prob >= 0.0f && sil_prob < 1.0f))
    LK_ERR << "--sil-prob must be in [0, 1), got " << sil_prob;
  if (optional_silence < 0)
    LK_ERR << "--optional-silence must be a phone id or 0, got "
           << optional_silence;
  if (!(transition_scale >= 0.0f) || !(self_loop_scale >= 0.0f))
    LK_ERR << "--transition-scale and --self-loop-scale must be >= 0";
}

int32 AlignGraph::AddNode(int32 pdf) {
  auto it = std::find(pdfs.begin(), pdfs.end(), pdf);
  int32 col = static_cast<int32>(it - pdfs.begin());
  if (it == pdfs.end()) pdfs.push_back(pdf);
  node_col.push_back(col);
  arcs.emplace_back();
  return NumNodes() - 1;
}

int32 AlignGraph::MinFrames() const {
  std::vector<int32> dist(NumNodes(), -1);
  std::deque<int32> queue;
  for (const auto &s : start)
    if (dist[s.first] == -1) {
      dist[s.first] = 1;
      queue.push_back(s.first);
    }
  int32 best = 0;
  while (!queue.empty()) {
    int32 n = queue.front();
    queue.pop_front();
    for (const Arc &a : arcs[n]) {
      if (a.dest == kFinal) {
        if (best == 0 || dist[n] < best) best = dist[n];
      } else if (dist[a.dest] == -1) {
        dist[a.dest] = dist[n] + 1;
        queue.push_back(a.dest);
      }
    }
  }
  return best;
}

namespace {

double LogAdd(double a, double b) {
  if (a < b) std::swap(a, b);
  if (b == -std::numeric_limits<double>::infinity()) return a;
  return a + std::log1p(std::exp(b - a));
}

// A phone-level acyclic graph over "junctions" with phone arcs and epsilon
// arcs, expanded into HMM-state nodes by Expand().
struct PhoneGraph {
  struct PArc {
    int32 from, to, phone;  // phone 0: epsilon
    double weight;
  };
  int32 num_junctions = 1;  // junction 0 is the start
  int32 final_junction = 0;
  std::vector<PArc> arcs;
  int32 NewJunction() { return num_junctions++; }
  void Add(int32 from, int32 to, int32 phone, double w) {
    arcs.push_back({from, to, phone, w});
  }
};

// Epsilon closure of junction j: junction -> log weight (log-sum over the
// epsilon paths; the graph is acyclic).
void Closure(const PhoneGraph &g, const std::vector<std::vector<int32>> &out,
             int32 j, double w, std::map<int32, double> *result) {
  auto it = result->find(j);
  if (it == result->end())
    (*result)[j] = w;
  else
    it->second = LogAdd(it->second, w);
  for (int32 a : out[j])
    if (g.arcs[a].phone == 0) Closure(g, out, g.arcs[a].to, w + g.arcs[a].weight, result);
}

// The transition-state of (phone, hmm_state) in a model where it has one
// pdf (monophone models), for the builders called without a tree.
int32 FindTransitionState(const TransitionModel &tm, int32 phone,
                          int32 hmm_state) {
  int32 found = -1;
  for (int32 ts = 1; ts <= tm.NumTransitionStates(); ++ts) {
    const TransitionModel::Tuple &t = tm.TransitionStateToTuple(ts);
    if (t.phone == phone && t.hmm_state == hmm_state) {
      if (found != -1)
        LK_ERR << "Phone " << phone << " state " << hmm_state
               << " has several pdfs: context-dependent graphs need the tree";
      found = ts;
    }
  }
  return found;
}

}  // namespace

float TransitionWeight(const TransitionModel &tm, float transition_scale,
                       float self_loop_scale, int32 tid) {
  const int32 ts = tm.TransitionIdToTransitionState(tid);
  const float self_lp = tm.GetSelfLoopLogProb(ts);
  if (tm.IsSelfLoop(tid)) return self_loop_scale * self_lp;
  double log_not_self =
      std::isinf(self_lp) ? 0.0
                          : std::log1p(-std::exp(static_cast<double>(self_lp)));
  return static_cast<float>(
      transition_scale * tm.GetTransitionLogProbIgnoringSelfLoops(tid) +
      self_loop_scale * log_not_self);
}

void AddTransitionWeights(const TransitionModel &tm, float transition_scale,
                          float self_loop_scale, AlignGraph *graph) {
  for (auto &node_arcs : graph->arcs)
    for (AlignGraph::Arc &a : node_arcs)
      a.weight += TransitionWeight(tm, transition_scale, self_loop_scale, a.tid);
}

bool CheckAlignGraph(const AlignGraph &graph, const TransitionModel &tm,
                     int32 num_pdfs, std::string *error) {
  const int32 n = graph.NumNodes();
  for (int32 pdf : graph.pdfs)
    if (pdf < 0 || pdf >= num_pdfs) {
      *error = "the graph uses pdf " + std::to_string(pdf) +
               ", the model has " + std::to_string(num_pdfs);
      return false;
    }
  for (int32 node = 0; node < n; ++node) {
    const int32 pdf = graph.pdfs[graph.node_col[node]];
    for (const AlignGraph::Arc &a : graph.arcs[node]) {
      if (!tm.IsTransitionId(a.tid)) {
        *error = "node " + std::to_string(node) + " has an arc labelled " +
                 std::to_string(a.tid) + ", not a transition-id of the model (1.." +
                 std::to_string(tm.NumTransitionIds()) + ")";
        return false;
      }
      if (tm.TransitionIdToPdf(a.tid) != pdf) {
        *error = "node " + std::to_string(node) + " has pdf " +
                 std::to_string(pdf) + " but its arc's transition-id " +
                 std::to_string(a.tid) + " has pdf " +
                 std::to_string(tm.TransitionIdToPdf(a.tid)) +
                 " (was the graph compiled for another model?)";
        return false;
      }
    }
  }
  return true;
}

void WriteAlignGraph(std::ostream &os, bool binary, const AlignGraph &g) {
  WriteToken(os, binary, "<AlignGraph>");
  WriteToken(os, binary, "<Pdfs>");
  WriteIntegerVector(os, binary, g.pdfs);
  WriteToken(os, binary, "<NodeCols>");
  WriteIntegerVector(os, binary, g.node_col);
  WriteToken(os, binary, "<Start>");
  WriteBasicType(os, binary, static_cast<int32>(g.start.size()));
  for (const auto &s : g.start) {
    WriteBasicType(os, binary, s.first);
    WriteBasicType(os, binary, s.second);
  }
  WriteToken(os, binary, "<Arcs>");
  WriteBasicType(os, binary, g.NumNodes());
  for (const auto &node_arcs : g.arcs) {
    WriteBasicType(os, binary, static_cast<int32>(node_arcs.size()));
    for (const AlignGraph::Arc &a : node_arcs) {
      WriteBasicType(os, binary, a.dest);
      WriteBasicType(os, binary, a.tid);
      WriteBasicType(os, binary, a.weight);
    }
  }
  WriteToken(os, binary, "</AlignGraph>");
}

void ReadAlignGraph(std::istream &is, bool binary, AlignGraph *g) {
  *g = AlignGraph();
  ExpectToken(is, binary, "<AlignGraph>");
  ExpectToken(is, binary, "<Pdfs>");
  ReadIntegerVector(is, binary, &g->pdfs);
  ExpectToken(is, binary, "<NodeCols>");
  ReadIntegerVector(is, binary, &g->node_col);
  const int32 num_nodes = static_cast<int32>(g->node_col.size());
  const int32 num_cols = static_cast<int32>(g->pdfs.size());
  for (int32 c : g->node_col)
    if (c < 0 || c >= num_cols)
      LK_ERR << "AlignGraph: node column " << c << " out of range (" << num_cols
             << " pdfs)";
  const int32 kMaxCount = 1 << 26;
  int32 k;
  ExpectToken(is, binary, "<Start>");
  ReadBasicType(is, binary, &k);
  if (k < 0 || k > num_nodes) LK_ERR << "AlignGraph: bad number of entry nodes " << k;
  g->start.resize(k);
  for (auto &s : g->start) {
    ReadBasicType(is, binary, &s.first);
    ReadBasicType(is, binary, &s.second);
    if (s.first < 0 || s.first >= num_nodes)
      LK_ERR << "AlignGraph: entry node " << s.first << " out of range ("
             << num_nodes << " nodes)";
  }
  ExpectToken(is, binary, "<Arcs>");
  ReadBasicType(is, binary, &k);
  if (k != num_nodes)
    LK_ERR << "AlignGraph: arcs for " << k << " nodes, expected " << num_nodes;
  g->arcs.resize(num_nodes);
  for (auto &node_arcs : g->arcs) {
    ReadBasicType(is, binary, &k);
    if (k < 0 || k > kMaxCount) LK_ERR << "AlignGraph: bad number of arcs " << k;
    node_arcs.resize(k);
    for (AlignGraph::Arc &a : node_arcs) {
      ReadBasicType(is, binary, &a.dest);
      ReadBasicType(is, binary, &a.tid);
      ReadBasicType(is, binary, &a.weight);
      if (a.dest < AlignGraph::kFinal || a.dest >= num_nodes)
        LK_ERR << "AlignGraph: arc destination " << a.dest << " out of range ("
               << num_nodes << " nodes)";
      if (!std::isfinite(a.weight))
        LK_ERR << "AlignGraph: arc weight " << a.weight << " is not finite";
    }
  }
  ExpectToken(is, binary, "</AlignGraph>");
}

void AlignGraphHolder::Write(std::ostream &os, bool binary, const T &t) {
  InitKaldiOutputStream(os, binary);
  WriteAlignGraph(os, binary, t);
  if (!binary) os << '\n';
}

void AlignGraphHolder::Read(std::istream &is) {
  bool binary;
  InitKaldiInputStream(is, &binary);
  ReadAlignGraph(is, binary, &t_);
  if (!binary) internal::ConsumeLineEnd(is, "AlignGraph");
}

bool AlignGraphHolder::ExtractRange(const T &, const std::string &range, T *) {
  LK_ERR << "Range specifier " << range << " is only allowed for matrices";
  return false;
}

ContextStateLookup::ContextStateLookup(const TransitionModel &trans_model,
                                       const ContextDependency *ctx_dep)
    : tm_(trans_model), ctx_dep_(ctx_dep) {
  if (!ctx_dep_) return;
  const int32 n = ctx_dep_->ContextWidth(), p = ctx_dep_->CentralPosition();
  left_ = p;
  right_ = n - 1 - p;
  // Wider windows would need the phone two positions away, which the
  // phone-pair expansion of the graph does not track.
  if (left_ > 1 || right_ > 1)
    LK_ERR << "Training graphs support trees with at most one phone of "
           << "context on each side; this tree has context width " << n
           << " and central position " << p;
}

int32 ContextStateLookup::Get(int32 left, int32 phone, int32 hmm_state,
                              int32 right, std::string *error) const {
  if (!ctx_dep_) {
    auto key = std::make_pair(phone, hmm_state);
    auto it = mono_cache_.find(key);
    if (it != mono_cache_.end()) return it->second;
    int32 ts = FindTransitionState(tm_, phone, hmm_state);
    if (ts < 0)
      *error = "phone " + std::to_string(phone) + " state " +
               std::to_string(hmm_state) + " is not in the transition model";
    mono_cache_[key] = ts;
    return ts;
  }
  const HmmTopology::TopologyEntry &entry =
      tm_.GetTopo().TopologyForPhone(phone);
  std::vector<int32> window;
  if (left_) window.push_back(left);
  window.push_back(phone);
  if (right_) window.push_back(right);
  int32 pdf;
  if (!ctx_dep_->Compute(window, entry[hmm_state].pdf_class, &pdf)) {
    std::ostringstream os;
    os << "the tree has no pdf for phone " << phone << " pdf class "
       << entry[hmm_state].pdf_class << " in context (";
    for (size_t i = 0; i < window.size(); ++i) os << (i ? " " : "") << window[i];
    os << ")";
    *error = os.str();
    return -1;
  }
  int32 ts = tm_.TupleToTransitionState(phone, hmm_state, pdf);
  if (ts < 0)
    *error = "the transition model has no state for phone " +
             std::to_string(phone) + " hmm-state " + std::to_string(hmm_state) +
             " with pdf " + std::to_string(pdf) +
             " (the tree does not belong to the model)";
  return ts;
}

namespace {

// One copy of a phone arc: the contexts it stands for are lefts x rights
// (a rectangle, so that any path entering from one of its left phones and
// leaving to one of its right phones has the pdfs of its true context).
struct PhoneCopy {
  std::vector<int32> lefts, rights;  // sorted; empty when not used
  std::vector<int32> ts;             // transition-state per emitting state
  std::vector<int32> nodes;          // graph node per emitting state
};

bool Contains(const std::vector<int32> &v, int32 x) {
  return std::binary_search(v.begin(), v.end(), x);
}

// Backward epsilon closure: junctions from which j is reached by epsilon
// arcs alone (j included).
void BackClosure(const PhoneGraph &g, const std::vector<std::vector<int32>> &in,
                 int32 j, std::set<int32> *result) {
  if (!result->insert(j).second) return;
  for (int32 a : in[j])
    if (g.arcs[a].phone == 0) BackClosure(g, in, g.arcs[a].from, result);
}

bool Expand(const ContextStateLookup &lookup, const PhoneGraph &g,
            const TrainingGraphOptions &opts, AlignGraph *graph,
            std::string *error) {
  *graph = AlignGraph();
  const TransitionModel &tm = lookup.Model();
  const HmmTopology &topo = tm.GetTopo();
  const int32 num_arcs = static_cast<int32>(g.arcs.size());
  std::vector<std::vector<int32>> out(g.num_junctions), in(g.num_junctions);
  for (int32 a = 0; a < num_arcs; ++a) {
    out[g.arcs[a].from].push_back(a);
    in[g.arcs[a].to].push_back(a);
  }
  // Phone arcs reachable from junction j through epsilons, with the
  // log weight of the epsilon paths, and the weight of reaching the end.
  auto successors = [&](int32 j, std::vector<std::pair<int32, double>> *dests,
                        double *final_w) {
    std::map<int32, double> closure;
    Closure(g, out, j, 0.0, &closure);
    dests->clear();
    *final_w = -std::numeric_limits<double>::infinity();
    for (const auto &c : closure) {
      if (c.first == g.final_junction) *final_w = LogAdd(*final_w, c.second);
      for (int32 a : out[c.first])
        if (g.arcs[a].phone != 0)
          dests->emplace_back(a, c.second + g.arcs[a].weight);
    }
  };
  // The neighbouring phones of each phone arc (0: the utterance edge).
  const bool use_left = lookup.LeftContext() > 0,
             use_right = lookup.RightContext() > 0;
  std::vector<std::vector<std::pair<int32, double>>> succ(num_arcs);
  std::vector<double> succ_final(num_arcs);
  std::vector<std::vector<PhoneCopy>> copies(num_arcs);
  std::unordered_map<int32, int32> pdf_col;
  auto add_node = [&](int32 pdf) {
    auto it = pdf_col.find(pdf);
    int32 col;
    if (it == pdf_col.end()) {
      col = static_cast<int32>(graph->pdfs.size());
      pdf_col[pdf] = col;
      graph->pdfs.push_back(pdf);
    } else {
      col = it->second;
    }
    graph->node_col.push_back(col);
    graph->arcs.emplace_back();
    return graph->NumNodes() - 1;
  };
  int64 num_contexts = 0;
  for (int32 a = 0; a < num_arcs; ++a) {
    int32 phone = g.arcs[a].phone;
    if (phone == 0) continue;
    if (!topo.IsPhone(phone)) {
      *error = "phone " + std::to_string(phone) + " has no HMM topology";
      return false;
    }
    successors(g.arcs[a].to, &succ[a], &succ_final[a]);
    std::vector<int32> lefts(1, 0), rights(1, 0);
    if (use_left) {
      std::set<int32> back, ls;
      BackClosure(g, in, g.arcs[a].from, &back);
      for (int32 j : back) {
        if (j == 0) ls.insert(0);
        for (int32 b : in[j])
          if (g.arcs[b].phone != 0) ls.insert(g.arcs[b].phone);
      }
      lefts.assign(ls.begin(), ls.end());
    }
    if (use_right) {
      std::set<int32> rs;
      if (!std::isinf(succ_final[a])) rs.insert(0);
      for (const auto &d : succ[a]) rs.insert(g.arcs[d.first].phone);
      rights.assign(rs.begin(), rs.end());
    }
    const int32 num_states =
        static_cast<int32>(topo.TopologyForPhone(phone).size()) - 1;
    // Transition-state sequence of every context, interned.
    std::map<std::vector<int32>, int32> seq_id;
    std::vector<std::vector<int32>> seqs;
    std::vector<std::vector<int32>> table(lefts.size(),
                                          std::vector<int32>(rights.size()));
    for (size_t li = 0; li < lefts.size(); ++li)
      for (size_t ri = 0; ri < rights.size(); ++ri) {
        std::vector<int32> seq(num_states);
        for (int32 s = 0; s < num_states; ++s) {
          seq[s] = lookup.Get(lefts[li], phone, s, rights[ri], error);
          if (seq[s] < 0) return false;
        }
        auto ins = seq_id.emplace(seq, static_cast<int32>(seqs.size()));
        if (ins.second) seqs.push_back(seq);
        table[li][ri] = ins.first->second;
        ++num_contexts;
      }
    // Left phones with the same row of sequences share copies; within such
    // a group, right phones with the same sequence share one copy.
    std::map<std::vector<int32>, std::vector<int32>> groups;
    std::vector<const std::vector<int32> *> group_order;
    for (size_t li = 0; li < lefts.size(); ++li) {
      auto ins = groups.emplace(table[li], std::vector<int32>());
      if (ins.second) group_order.push_back(&ins.first->first);
      ins.first->second.push_back(lefts[li]);
    }
    for (const std::vector<int32> *row : group_order) {
      const std::vector<int32> &group_lefts = groups[*row];
      std::vector<int32> copy_of_seq(seqs.size(), -1);
      for (size_t ri = 0; ri < rights.size(); ++ri) {
        int32 id = (*row)[ri];
        if (copy_of_seq[id] < 0) {
          copy_of_seq[id] = static_cast<int32>(copies[a].size());
          PhoneCopy c;
          if (use_left) c.lefts = group_lefts;
          c.ts = seqs[id];
          copies[a].push_back(std::move(c));
        }
        if (use_right) copies[a][copy_of_seq[id]].rights.push_back(rights[ri]);
      }
    }
    for (PhoneCopy &c : copies[a])
      for (int32 s = 0; s < num_states; ++s)
        c.nodes.push_back(add_node(tm.TransitionStateToTuple(c.ts[s]).pdf));
  }
  // Arcs into the copies of phone arc b after phone `prev` (0: the start)
  // with weight w, for copy c of the previous arc (null at the start).
  auto link = [&](const PhoneCopy *from, int32 prev, int32 b, double w,
                  std::vector<std::pair<int32, float>> *dests) {
    if (use_right && from && !Contains(from->rights, g.arcs[b].phone)) return;
    for (const PhoneCopy &c : copies[b])
      if (!use_left || Contains(c.lefts, prev))
        dests->emplace_back(c.nodes[0], static_cast<float>(w));
  };
  {
    std::vector<std::pair<int32, double>> start;
    double final_w;
    successors(0, &start, &final_w);
    for (const auto &d : start) link(nullptr, 0, d.first, d.second, &graph->start);
  }
  std::vector<std::pair<int32, float>> dests;
  for (int32 a = 0; a < num_arcs; ++a) {
    int32 phone = g.arcs[a].phone;
    if (phone == 0) continue;
    const int32 final_state =
        static_cast<int32>(topo.TopologyForPhone(phone).size()) - 1;
    for (const PhoneCopy &c : copies[a]) {
      dests.clear();
      for (const auto &d : succ[a]) link(&c, phone, d.first, d.second, &dests);
      bool to_final = !std::isinf(succ_final[a]) &&
                      (!use_right || Contains(c.rights, 0));
      for (int32 s = 0; s < final_state; ++s) {
        int32 ts = c.ts[s], node = c.nodes[s];
        for (int32 i = 0; i < tm.NumTransitionIndices(ts); ++i) {
          int32 tid = tm.PairToTransitionId(ts, i);
          int32 dest = tm.TransitionIdToDestState(tid);
          float w = TransitionWeight(tm, opts.transition_scale,
                                     opts.self_loop_scale, tid);
          if (dest != final_state) {
            graph->arcs[node].push_back({c.nodes[dest], tid, w});
          } else {
            for (const auto &d : dests)
              graph->arcs[node].push_back({d.first, tid, w + d.second});
            if (to_final)
              graph->arcs[node].push_back(
                  {AlignGraph::kFinal, tid,
                   static_cast<float>(w + succ_final[a])});
          }
        }
      }
    }
  }
  if (GetVerboseLevel() >= 2) {
    int64 num_graph_arcs = 0, num_phone_arcs = 0, num_copies = 0;
    for (const auto &v : graph->arcs) num_graph_arcs += v.size();
    for (int32 a = 0; a < num_arcs; ++a)
      if (g.arcs[a].phone != 0) {
        ++num_phone_arcs;
        num_copies += copies[a].size();
      }
    LK_VLOG(2) << "Graph: " << num_phone_arcs << " phone arcs, "
               << num_contexts << " contexts in " << num_copies
               << " copies; " << graph->NumNodes() << " nodes, "
               << num_graph_arcs << " arcs, " << graph->pdfs.size() << " pdfs";
  }
  return true;
}

// Adds optional silence from junction j to a new junction; returns it.
int32 AddOptionalSilence(PhoneGraph *g, int32 j,
                         const TrainingGraphOptions &opts) {
  int32 next = g->NewJunction();
  if (opts.optional_silence > 0 && opts.sil_prob > 0.0f) {
    g->Add(j, next, opts.optional_silence, std::log(opts.sil_prob));
    g->Add(j, next, 0, std::log1p(-opts.sil_prob));
  } else {
    g->Add(j, next, 0, 0.0);
  }
  return next;
}

void AddPhoneChain(PhoneGraph *g, int32 from, int32 to,
                   const std::vector<int32> &phones) {
  if (phones.empty()) {
    g->Add(from, to, 0, 0.0);
    return;
  }
  int32 cur = from;
  for (size_t i = 0; i < phones.size(); ++i) {
    int32 next = (i + 1 == phones.size()) ? to : g->NewJunction();
    g->Add(cur, next, phones[i], 0.0);
    cur = next;
  }
}

}  // namespace

bool BuildTrainingGraph(const TransitionModel &trans_model,
                        const ContextDependency *ctx_dep,
                        const Lexicon &lexicon,
                        const std::vector<int32> &words,
                        const TrainingGraphOptions &opts, AlignGraph *graph,
                        std::string *error) {
  PhoneGraph g;
  int32 cur = AddOptionalSilence(&g, 0, opts);
  for (int32 w : words) {
    const auto *prons = lexicon.Pronunciations(w);
    if (!prons) {
      *error = "word id " + std::to_string(w) + " is not in the lexicon";
      return false;
    }
    int32 end = g.NewJunction();
    for (const auto &pron : *prons) AddPhoneChain(&g, cur, end, pron);
    cur = AddOptionalSilence(&g, end, opts);
  }
  g.final_junction = cur;
  ContextStateLookup lookup(trans_model, ctx_dep);
  return Expand(lookup, g, opts, graph, error);
}

bool BuildTrainingGraph(const TransitionModel &trans_model,
                        const Lexicon &lexicon,
                        const std::vector<int32> &words,
                        const TrainingGraphOptions &opts, AlignGraph *graph,
                        std::string *error) {
  return BuildTrainingGraph(trans_model, nullptr, lexicon, words, opts, graph,
                            error);
}

void BuildLinearPhoneGraph(const TransitionModel &trans_model,
                           const ContextDependency *ctx_dep,
                           const std::vector<int32> &phones,
                           const TrainingGraphOptions &opts,
                           AlignGraph *graph) {
  PhoneGraph g;
  int32 end = g.NewJunction();
  AddPhoneChain(&g, 0, end, phones);
  g.final_junction = end;
  std::string error;
  ContextStateLookup lookup(trans_model, ctx_dep);
  if (!Expand(lookup, g, opts, graph, &error))
    LK_ERR << "BuildLinearPhoneGraph: " << error;
}

void BuildLinearPhoneGraph(const TransitionModel &trans_model,
                           const std::vector<int32> &phones,
                           const TrainingGraphOptions &opts,
                           AlignGraph *graph) {
  BuildLinearPhoneGraph(trans_model, nullptr, phones, opts, graph);
}

bool EqualAlign(const TransitionModel &tm, const Lexicon &lexicon,
                const std::vector<int32> &words, int32 num_frames,
                int32 silence_phone, std::vector<int32> *alignment,
                std::string *error) {
  return EqualAlign(tm, nullptr, lexicon, words, num_frames, silence_phone,
                    alignment, error);
}

bool EqualAlign(const TransitionModel &tm, const ContextDependency *ctx_dep,
                const Lexicon &lexicon, const std::vector<int32> &words,
                int32 num_frames, int32 silence_phone,
                std::vector<int32> *alignment, std::string *error) {
  alignment->clear();
  ContextStateLookup lookup(tm, ctx_dep);
  const HmmTopology &topo = tm.GetTopo();
  // The state path: (transition-state, self-loop tid, tid to the next state).
  struct Step {
    int32 self_tid, next_tid;
  };
  std::vector<Step> path;
  std::vector<int32> phones;
  for (int32 w : words) {
    const auto *prons = lexicon.Pronunciations(w);
    if (!prons) {
      *error = "word id " + std::to_string(w) + " is not in the lexicon";
      return false;
    }
    phones.insert(phones.end(), (*prons)[0].begin(), (*prons)[0].end());
  }
  if (silence_phone > 0) {
    if (!topo.IsPhone(silence_phone)) {
      *error = "silence phone " + std::to_string(silence_phone) +
               " has no HMM topology";
      return false;
    }
    // Silence at both ends trains the silence model from the first pass;
    // it is left out when the utterance could not hold it.
    int32 need = 0;
    for (int32 p : phones) need += static_cast<int32>(topo.TopologyForPhone(p).size()) - 1;
    need += 2 * (static_cast<int32>(topo.TopologyForPhone(silence_phone).size()) - 1);
    if (num_frames >= need) {
      phones.insert(phones.begin(), silence_phone);
      phones.push_back(silence_phone);
    }
  }
  {
    for (size_t k_phone = 0; k_phone < phones.size(); ++k_phone) {
      const int32 phone = phones[k_phone];
      const int32 left = k_phone > 0 ? phones[k_phone - 1] : 0;
      const int32 right = k_phone + 1 < phones.size() ? phones[k_phone + 1] : 0;
      if (!topo.IsPhone(phone)) {
        *error = "phone " + std::to_string(phone) + " has no HMM topology";
        return false;
      }
      const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phone);
      int32 n = static_cast<int32>(entry.size());
      // States visited: 0, 1, ..., n-2 if each i -> i+1 exists, else the
      // shortest path (breadth-first, lowest destination first).
      std::vector<int32> states;
      bool linear = true;
      for (int32 s = 0; s + 1 < n && linear; ++s) {
        bool has = false;
        for (const auto &tr : entry[s].transitions) has |= (tr.first == s + 1);
        linear = has;
      }
      if (linear) {
        for (int32 s = 0; s + 1 < n; ++s) states.push_back(s);
      } else {
        std::vector<int32> prev(n, -2);
        std::deque<int32> q{0};
        prev[0] = -1;
        while (!q.empty()) {
          int32 s = q.front();
          q.pop_front();
          for (const auto &tr : entry[s].transitions)
            if (prev[tr.first] == -2) {
              prev[tr.first] = s;
              q.push_back(tr.first);
            }
        }
        for (int32 s = prev[n - 1]; s != -1; s = prev[s]) states.push_back(s);
        std::reverse(states.begin(), states.end());
      }
      for (size_t k = 0; k < states.size(); ++k) {
        int32 s = states[k];
        int32 dest = (k + 1 < states.size()) ? states[k + 1] : n - 1;
        int32 ts = lookup.Get(left, phone, s, right, error);
        if (ts < 0) return false;
        Step step{tm.SelfLoopOf(ts), 0};
        for (int32 i = 0; i < tm.NumTransitionIndices(ts); ++i) {
          int32 tid = tm.PairToTransitionId(ts, i);
          if (tm.TransitionIdToDestState(tid) == dest) step.next_tid = tid;
        }
        LK_ASSERT(step.next_tid != 0);
        path.push_back(step);
      }
    }
  }
  int32 n = static_cast<int32>(path.size());
  if (n == 0) {
    *error = "the transcript has no phones";
    return false;
  }
  if (num_frames < n) {
    *error = "too short: " + std::to_string(num_frames) + " frames for " +
             std::to_string(n) + " HMM states";
    return false;
  }
  bool need_self_loops = num_frames > n;
  for (const Step &s : path)
    if (need_self_loops && s.self_tid == 0) {
      // Without self-loops every state takes exactly one frame.
      *error = "a state on the path has no self-loop; cannot spread " +
               std::to_string(num_frames) + " frames over " +
               std::to_string(n) + " states";
      return false;
    }
  alignment->reserve(num_frames);
  for (int32 k = 0; k < n; ++k) {
    int64 begin = static_cast<int64>(k) * num_frames / n;
    int64 end = static_cast<int64>(k + 1) * num_frames / n;
    for (int64 t = begin; t + 1 < end; ++t) alignment->push_back(path[k].self_tid);
    alignment->push_back(path[k].next_tid);
  }
  return true;
}

}  // namespace lipkit
