// seq/den-graph.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/den-graph.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>

#include "base/log.h"

namespace lipkit {

void DenGraph::SetArcs(const std::vector<int32> &src,
                       const std::vector<int32> &dest,
                       const std::vector<double> &prob) {
  LK_ASSERT(src.size() == dest.size() && src.size() == prob.size());
  const int32 n = NumNodes();
  arc_begin.assign(n + 1, 0);
  for (int32 s : src) {
    LK_ASSERT(s >= 0 && s < n);
    arc_begin[s + 1]++;
  }
  std::partial_sum(arc_begin.begin(), arc_begin.end(), arc_begin.begin());
  std::vector<int32> fill(arc_begin.begin(), arc_begin.end() - 1);
  arc_dest.resize(src.size());
  arc_prob.resize(src.size());
  for (size_t a = 0; a < src.size(); a++) {
    const int32 pos = fill[src[a]]++;
    arc_dest[pos] = dest[a];
    arc_prob[pos] = prob[a];
  }
}

void DenGraph::Check() const {
  const int32 n = NumNodes();
  if (static_cast<int32>(node_phone.size()) != n ||
      static_cast<int32>(initial.size()) != n ||
      static_cast<int32>(final_prob.size()) != n ||
      static_cast<int32>(arc_begin.size()) != n + 1 ||
      arc_begin[n] != NumArcs() || arc_prob.size() != arc_dest.size())
    LK_ERR << "Denominator graph: inconsistent array sizes";
  for (int32 i = 0; i < n; i++) {
    if (node_pdf[i] < 0 || node_pdf[i] >= num_pdfs)
      LK_ERR << "Denominator graph: node " << i << " has pdf " << node_pdf[i]
             << ", outside [0, " << num_pdfs << ")";
    if (!(initial[i] >= 0 && std::isfinite(initial[i]) &&
          final_prob[i] >= 0 && std::isfinite(final_prob[i])))
      LK_ERR << "Denominator graph: bad initial/final probability at node " << i;
  }
  for (int32 a = 0; a < NumArcs(); a++)
    if (arc_dest[a] < 0 || arc_dest[a] >= n ||
        !(arc_prob[a] >= 0 && std::isfinite(arc_prob[a])))
      LK_ERR << "Denominator graph: bad arc " << a;
}

void DenGraphOptions::Register(OptionsItf *opts) {
  opts->Register("transition-scale", &transition_scale,
                 "Scale on the HMM transition log-probabilities in the "
                 "denominator graph");
  opts->Register("duration-scale", &duration_scale,
                 "Scale on the expected stay in each HMM state, for frame "
                 "rates other than the HMMs' (e.g. 0.6 for 60 fps features "
                 "with 100 fps HMMs)");
  opts->Register("skip-prob", &skip_prob,
                 "Share of each transition between HMM states that skips the "
                 "next state (phones shorter than their states, e.g. 0.3 at "
                 "60 fps)");
}

void DenGraphOptions::Validate() const {
  if (!(transition_scale >= 0))
    LK_ERR << "--transition-scale must be >= 0, got " << transition_scale;
  if (!(duration_scale > 0))
    LK_ERR << "--duration-scale must be > 0, got " << duration_scale;
  if (!(skip_prob >= 0 && skip_prob < 1))
    LK_ERR << "--skip-prob must be in [0, 1), got " << skip_prob;
}

namespace {

// One phone's HMM as the graph needs it: the pdf of each emitting state,
// the arcs between them and the exit probability of each.
struct PhoneHmm {
  std::vector<int32> pdf;
  std::vector<std::pair<std::pair<int32, int32>, double>> arcs;
  std::vector<double> exit;
};

PhoneHmm MakePhoneHmm(const TransitionModel &tm, int32 phone,
                      const DenGraphOptions &opts) {
  const HmmTopology::TopologyEntry &entry = tm.GetTopo().TopologyForPhone(phone);
  const int32 n = static_cast<int32>(entry.size()) - 1;  // emitting states
  PhoneHmm hmm;
  hmm.pdf.assign(n, -1);
  // m[i][j]: probability of i -> j, with j == n leaving the phone.
  std::vector<std::vector<double>> m(n, std::vector<double>(n + 1, 0.0));
  for (int32 ts = 1; ts <= tm.NumTransitionStates(); ts++) {
    const TransitionModel::Tuple &tup = tm.TransitionStateToTuple(ts);
    if (tup.phone != phone) continue;
    if (hmm.pdf[tup.hmm_state] >= 0)
      LK_ERR << "Phone " << phone << ", HMM state " << tup.hmm_state
             << " has more than one pdf (a context-dependent model); the "
             << "denominator graph supports context-independent models only";
    hmm.pdf[tup.hmm_state] = tup.pdf;
    for (int32 k = 0; k < tm.NumTransitionIndices(ts); k++) {
      const int32 tid = tm.PairToTransitionId(ts, k);
      m[tup.hmm_state][tm.TransitionIdToDestState(tid)] +=
          std::exp(tm.GetTransitionLogProb(tid));
    }
  }
  for (int32 s = 0; s < n; s++)
    if (hmm.pdf[s] < 0)
      LK_ERR << "Phone " << phone << ", HMM state " << s
             << " has no pdf in the transition model";
  // Other frame rate: a state's expected stay 1 / (1 - loop) times
  // duration_scale (at least one frame), the leaving arcs rescaled.
  if (opts.duration_scale != 1.0) {
    for (int32 i = 0; i < n; i++) {
      const double loop = m[i][i];
      if (!(loop > 0 && loop < 1)) continue;
      const double leave = std::min(1.0, (1.0 - loop) / opts.duration_scale);
      m[i][i] = 1.0 - leave;
      for (int32 j = 0; j <= n; j++)
        if (j != i) m[i][j] *= leave / (1.0 - loop);
    }
  }
  // Skips: a share skip_prob of each arc i -> j (j != i, j a state) goes on
  // to where j leads, as if j took no frame, so that a phone can be shorter
  // than its number of states (at a lower frame rate).
  if (opts.skip_prob > 0) {
    const std::vector<std::vector<double>> m0 = m;
    for (int32 i = 0; i < n; i++)
      for (int32 j = 0; j < n; j++) {
        if (j == i || m0[i][j] <= 0 || !(m0[j][j] < 1)) continue;
        const double moved = opts.skip_prob * m0[i][j];
        m[i][j] -= moved;
        for (int32 k = 0; k <= n; k++)
          if (k != j) m[i][k] += moved * m0[j][k] / (1.0 - m0[j][j]);
      }
  }
  hmm.exit.assign(n, 0.0);
  for (int32 i = 0; i < n; i++)
    for (int32 j = 0; j <= n; j++) {
      if (m[i][j] <= 0) continue;
      const double p = std::pow(m[i][j], opts.transition_scale);
      if (j == n) hmm.exit[i] = p;
      else hmm.arcs.push_back({{i, j}, p});
    }
  return hmm;
}

}  // namespace

void PdfEquivalentPhoneMap(const TransitionModel &trans_model,
                           std::vector<int32> *phone_map) {
  const std::vector<int32> &phones = trans_model.GetPhones();
  phone_map->assign(phones.empty() ? 1 : phones.back() + 1, 0);
  // Key: the pdf per state, the arcs and which states can exit.  The
  // probabilities are not compared: training re-estimates them per phone,
  // so variants differ slightly, and the graph uses the representative's.
  std::map<std::vector<int32>, int32> seen;
  for (int32 p : phones) {
    const PhoneHmm hmm = MakePhoneHmm(trans_model, p, DenGraphOptions());
    std::vector<int32> key(hmm.pdf);
    key.push_back(-1);
    for (const auto &arc : hmm.arcs) {
      key.push_back(arc.first.first);
      key.push_back(arc.first.second);
    }
    key.push_back(-1);
    for (double e : hmm.exit) key.push_back(e > 0);
    (*phone_map)[p] = seen.emplace(key, p).first->second;
  }
}

void BuildDenGraph(const TransitionModel &trans_model, const PhoneLm &lm,
                   const DenGraphOptions &opts, DenGraph *graph) {
  opts.Validate();
  const std::vector<int32> &phones = lm.Phones();
  std::map<int32, PhoneHmm> hmms;
  for (int32 p : phones) {
    if (!trans_model.GetTopo().IsPhone(p))
      LK_ERR << "Phone " << p << " of the phone sequences has no HMM in the "
             << "transition model";
    hmms[p] = MakePhoneHmm(trans_model, p, opts);
  }
  *graph = DenGraph();
  graph->num_pdfs = trans_model.NumPdfs();
  // Copies are created as the n-gram states are reached from the start.
  std::map<std::pair<int32, int32>, int32> copy_first;  // (phone, lm state)
  std::vector<std::pair<int32, int32>> queue;
  auto copy_of = [&](int32 phone, int32 lm_state) {
    auto key = std::make_pair(phone, lm_state);
    auto it = copy_first.find(key);
    if (it != copy_first.end()) return it->second;
    const int32 first = graph->NumNodes();
    for (int32 pdf : hmms[phone].pdf) {
      graph->node_pdf.push_back(pdf);
      graph->node_phone.push_back(phone);
    }
    copy_first[key] = first;
    queue.push_back(key);
    return first;
  };
  std::vector<std::pair<int32, double>> start;
  const int32 s0 = lm.StartState();
  for (int32 q : phones)
    start.push_back({copy_of(q, lm.NextState(s0, q)),
                     std::exp(lm.LogProb(s0, q))});
  std::vector<int32> src, dest;
  std::vector<double> prob;
  std::vector<std::pair<int32, double>> finals;
  for (size_t k = 0; k < queue.size(); k++) {
    const int32 phone = queue[k].first, h = queue[k].second;
    const int32 first = copy_first[queue[k]];
    const PhoneHmm &hmm = hmms[phone];
    for (const auto &arc : hmm.arcs) {
      src.push_back(first + arc.first.first);
      dest.push_back(first + arc.first.second);
      prob.push_back(arc.second);
    }
    for (int32 s = 0; s < static_cast<int32>(hmm.exit.size()); s++) {
      if (hmm.exit[s] <= 0) continue;
      for (int32 q : phones) {
        const int32 entry = copy_of(q, lm.NextState(h, q));
        src.push_back(first + s);
        dest.push_back(entry);
        prob.push_back(hmm.exit[s] * std::exp(lm.LogProb(h, q)));
      }
      finals.push_back(
          {first + s, hmm.exit[s] * std::exp(lm.LogProb(h, PhoneLm::kEos))});
    }
  }
  const int32 n = graph->NumNodes();
  graph->initial.assign(n, 0.0);
  graph->final_prob.assign(n, 0.0);
  for (const auto &s : start) graph->initial[s.first] += s.second;
  for (const auto &f : finals) graph->final_prob[f.first] += f.second;
  graph->SetArcs(src, dest, prob);
  graph->Check();
}

}  // namespace lipkit
