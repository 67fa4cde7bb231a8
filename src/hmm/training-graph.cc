// hmm/training-graph.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/training-graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "base/log.h"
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

// The transition-state of (phone, hmm_state); monophone models have one.
int32 FindTransitionState(const TransitionModel &tm, int32 phone,
                          int32 hmm_state) {
  int32 found = -1;
  for (int32 ts = 1; ts <= tm.NumTransitionStates(); ++ts) {
    const TransitionModel::Tuple &t = tm.TransitionStateToTuple(ts);
    if (t.phone == phone && t.hmm_state == hmm_state) {
      if (found != -1)
        LK_ERR << "Phone " << phone << " state " << hmm_state
               << " has several pdfs: context-dependent graphs need the "
               << "tree, which this graph builder does not use yet";
      found = ts;
    }
  }
  return found;
}

struct PhoneHmmCache {
  // Per phone: transition-state of each emitting state.
  std::map<int32, std::vector<int32>> ts_of_phone;
};

bool Expand(const TransitionModel &tm, const PhoneGraph &g,
            const TrainingGraphOptions &opts, AlignGraph *graph,
            std::string *error) {
  *graph = AlignGraph();
  const HmmTopology &topo = tm.GetTopo();
  std::vector<std::vector<int32>> out(g.num_junctions);
  for (size_t a = 0; a < g.arcs.size(); ++a) out[g.arcs[a].from].push_back(a);
  // Nodes of each phone arc.
  std::vector<std::vector<int32>> nodes_of_arc(g.arcs.size());
  std::vector<std::vector<int32>> ts_of_arc(g.arcs.size());
  for (size_t a = 0; a < g.arcs.size(); ++a) {
    int32 phone = g.arcs[a].phone;
    if (phone == 0) continue;
    if (!topo.IsPhone(phone)) {
      *error = "phone " + std::to_string(phone) + " has no HMM topology";
      return false;
    }
    const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phone);
    for (int32 s = 0; s + 1 < static_cast<int32>(entry.size()); ++s) {
      int32 ts = FindTransitionState(tm, phone, s);
      if (ts < 0) {
        *error = "phone " + std::to_string(phone) + " state " +
                 std::to_string(s) + " is not in the transition model";
        return false;
      }
      ts_of_arc[a].push_back(ts);
      nodes_of_arc[a].push_back(graph->AddNode(tm.TransitionStateToTuple(ts).pdf));
    }
  }
  // Destinations reachable from junction j: (node, weight) and the final
  // weight (if the final junction is reachable).
  auto successors = [&](int32 j, std::vector<std::pair<int32, float>> *dests,
                        double *final_w) {
    std::map<int32, double> closure;
    Closure(g, out, j, 0.0, &closure);
    dests->clear();
    *final_w = -std::numeric_limits<double>::infinity();
    for (const auto &c : closure) {
      if (c.first == g.final_junction) *final_w = LogAdd(*final_w, c.second);
      for (int32 a : out[c.first])
        if (g.arcs[a].phone != 0)
          dests->emplace_back(nodes_of_arc[a][0],
                              static_cast<float>(c.second + g.arcs[a].weight));
    }
  };
  std::vector<std::pair<int32, float>> dests;
  double final_w;
  successors(0, &graph->start, &final_w);
  for (size_t a = 0; a < g.arcs.size(); ++a) {
    int32 phone = g.arcs[a].phone;
    if (phone == 0) continue;
    const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phone);
    int32 final_state = static_cast<int32>(entry.size()) - 1;
    successors(g.arcs[a].to, &dests, &final_w);
    for (int32 s = 0; s < final_state; ++s) {
      int32 ts = ts_of_arc[a][s], node = nodes_of_arc[a][s];
      float self_lp = tm.GetSelfLoopLogProb(ts);
      double log_not_self =
          std::isinf(self_lp) ? 0.0 : std::log1p(-std::exp(static_cast<double>(self_lp)));
      for (int32 i = 0; i < tm.NumTransitionIndices(ts); ++i) {
        int32 tid = tm.PairToTransitionId(ts, i);
        int32 dest = tm.TransitionIdToDestState(tid);
        float w;
        if (dest == s)
          w = opts.self_loop_scale * self_lp;
        else
          w = static_cast<float>(
              opts.transition_scale * tm.GetTransitionLogProbIgnoringSelfLoops(tid) +
              opts.self_loop_scale * log_not_self);
        if (dest != final_state) {
          graph->arcs[node].push_back({nodes_of_arc[a][dest], tid, w});
        } else {
          for (const auto &d : dests)
            graph->arcs[node].push_back({d.first, tid, w + d.second});
          if (!std::isinf(final_w))
            graph->arcs[node].push_back(
                {AlignGraph::kFinal, tid, static_cast<float>(w + final_w)});
        }
      }
    }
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
  return Expand(trans_model, g, opts, graph, error);
}

void BuildLinearPhoneGraph(const TransitionModel &trans_model,
                           const std::vector<int32> &phones,
                           const TrainingGraphOptions &opts,
                           AlignGraph *graph) {
  PhoneGraph g;
  int32 end = g.NewJunction();
  AddPhoneChain(&g, 0, end, phones);
  g.final_junction = end;
  std::string error;
  if (!Expand(trans_model, g, opts, graph, &error))
    LK_ERR << "BuildLinearPhoneGraph: " << error;
}

bool EqualAlign(const TransitionModel &tm, const Lexicon &lexicon,
                const std::vector<int32> &words, int32 num_frames,
                std::vector<int32> *alignment, std::string *error) {
  alignment->clear();
  const HmmTopology &topo = tm.GetTopo();
  // The state path: (transition-state, self-loop tid, tid to the next state).
  struct Step {
    int32 self_tid, next_tid;
  };
  std::vector<Step> path;
  for (int32 w : words) {
    const auto *prons = lexicon.Pronunciations(w);
    if (!prons) {
      *error = "word id " + std::to_string(w) + " is not in the lexicon";
      return false;
    }
    for (int32 phone : (*prons)[0]) {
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
        int32 ts = FindTransitionState(tm, phone, s);
        if (ts < 0) {
          *error = "phone " + std::to_string(phone) + " state " +
                   std::to_string(s) + " is not in the transition model";
          return false;
        }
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
