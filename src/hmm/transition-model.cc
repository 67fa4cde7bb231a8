// hmm/transition-model.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false -Wmaybe-uninitialized inside Eigen's
// vectorised reductions (sum of a double segment in MleUpdate).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "hmm/transition-model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "util/io-funcs.h"

namespace lipkit {

void MleTransitionUpdateConfig::Register(OptionsItf *opts) {
  opts->Register("transition-floor", &floor,
                 "Floor for transition probabilities");
  opts->Register("transition-min-count", &mincount,
                 "Minimum count of a transition-state for its probabilities "
                 "to be re-estimated");
}

TransitionModel::TransitionModel(const ContextDependency &ctx_dep,
                                 const HmmTopology &topo)
    : topo_(topo) {
  const int32 n = ctx_dep.ContextWidth(), p = ctx_dep.CentralPosition();
  // The pdfs a (phone, hmm-state) can take are found by asking the tree
  // about every context window: 0 (no phone, at the utterance edges) or
  // any phone of the topology at each position other than the central
  // one.  That is (P+1)^(N-1) questions per state, a few thousand for
  // triphones; wider contexts would need a walk over the tree instead.
  if (n < 1 || p < 0 || p >= n)
    LK_ERR << "TransitionModel: the tree has context width " << n
           << " and central position " << p;
  if (n > 3)
    LK_ERR << "TransitionModel: context width " << n << " is not supported "
           << "(at most 3, triphones)";
  std::vector<int32> context_values(1, 0);
  for (int32 phone : topo.GetPhones()) context_values.push_back(phone);
  const int32 num_values = static_cast<int32>(context_values.size());
  for (int32 phone : topo.GetPhones()) {
    const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phone);
    for (int32 s = 0; s + 1 < static_cast<int32>(entry.size()); ++s) {
      std::vector<int32> pdfs;
      std::vector<int32> window(n, 0), digit(n, 0);
      window[p] = phone;
      while (true) {
        for (int32 k = 0; k < n; ++k)
          if (k != p) window[k] = context_values[digit[k]];
        int32 pdf;
        if (ctx_dep.Compute(window, entry[s].pdf_class, &pdf))
          pdfs.push_back(pdf);
        int32 k = 0;
        for (; k < n; ++k) {
          if (k == p) continue;
          if (++digit[k] < num_values) break;
          digit[k] = 0;
        }
        if (k == n) break;
      }
      std::sort(pdfs.begin(), pdfs.end());
      pdfs.erase(std::unique(pdfs.begin(), pdfs.end()), pdfs.end());
      if (pdfs.empty())
        LK_ERR << "TransitionModel: the tree has no pdf for phone " << phone
               << ", pdf class " << entry[s].pdf_class << " in any context";
      for (int32 pdf : pdfs) tuples_.push_back({phone, s, pdf});
    }
  }
  std::sort(tuples_.begin(), tuples_.end());
  ComputeDerived();
  InitProbsFromTopo();
}

TransitionModel::TransitionModel(const HmmTopology &topo,
                                 std::vector<Tuple> tuples)
    : topo_(topo), tuples_(std::move(tuples)) {
  std::sort(tuples_.begin(), tuples_.end());
  tuples_.erase(std::unique(tuples_.begin(), tuples_.end()), tuples_.end());
  ComputeDerived();
  InitProbsFromTopo();
}

void TransitionModel::ComputeDerived() {
  int32 num_ts = static_cast<int32>(tuples_.size());
  state2id_.assign(num_ts + 2, 0);
  id2state_.assign(1, 0);
  num_pdfs_ = 0;
  int32 cur = 1;
  for (int32 ts = 1; ts <= num_ts; ++ts) {
    const Tuple &t = tuples_[ts - 1];
    const HmmTopology::TopologyEntry &entry = topo_.TopologyForPhone(t.phone);
    if (t.hmm_state < 0 || t.hmm_state + 1 >= static_cast<int32>(entry.size()))
      LK_ERR << "TransitionModel: phone " << t.phone << " has no emitting "
             << "hmm-state " << t.hmm_state;
    if (t.pdf < 0) LK_ERR << "TransitionModel: negative pdf id " << t.pdf;
    state2id_[ts] = cur;
    int32 n = static_cast<int32>(entry[t.hmm_state].transitions.size());
    for (int32 i = 0; i < n; ++i) id2state_.push_back(ts);
    cur += n;
    num_pdfs_ = std::max(num_pdfs_, t.pdf + 1);
  }
  state2id_[num_ts + 1] = cur;
}

void TransitionModel::InitProbsFromTopo() {
  log_probs_.setZero(NumTransitionIds() + 1);
  for (int32 ts = 1; ts <= NumTransitionStates(); ++ts) {
    const Tuple &t = tuples_[ts - 1];
    const auto &trans = topo_.TopologyForPhone(t.phone)[t.hmm_state].transitions;
    for (size_t i = 0; i < trans.size(); ++i)
      log_probs_[state2id_[ts] + i] = std::log(trans[i].second);
  }
}

int32 TransitionModel::TupleToTransitionState(int32 phone, int32 hmm_state,
                                              int32 pdf) const {
  Tuple t{phone, hmm_state, pdf};
  auto it = std::lower_bound(tuples_.begin(), tuples_.end(), t);
  if (it == tuples_.end() || !(*it == t)) return -1;
  return static_cast<int32>(it - tuples_.begin()) + 1;
}

int32 TransitionModel::PairToTransitionId(int32 ts, int32 trans_index) const {
  LK_ASSERT(ts >= 1 && ts <= NumTransitionStates());
  LK_ASSERT(trans_index >= 0 && trans_index < NumTransitionIndices(ts));
  return state2id_[ts] + trans_index;
}

int32 TransitionModel::NumTransitionIndices(int32 ts) const {
  return state2id_[ts + 1] - state2id_[ts];
}

int32 TransitionModel::TransitionIdToTransitionIndex(int32 tid) const {
  return tid - state2id_[id2state_[tid]];
}

int32 TransitionModel::TransitionIdToDestState(int32 tid) const {
  const Tuple &t = tuples_[id2state_[tid] - 1];
  return topo_.TopologyForPhone(t.phone)[t.hmm_state]
      .transitions[TransitionIdToTransitionIndex(tid)]
      .first;
}

bool TransitionModel::IsSelfLoop(int32 tid) const {
  return TransitionIdToDestState(tid) == TransitionIdToHmmState(tid);
}

bool TransitionModel::IsFinal(int32 tid) const {
  int32 phone = TransitionIdToPhone(tid);
  return TransitionIdToDestState(tid) + 1 ==
         static_cast<int32>(topo_.TopologyForPhone(phone).size());
}

int32 TransitionModel::SelfLoopOf(int32 ts) const {
  for (int32 tid = state2id_[ts]; tid < state2id_[ts + 1]; ++tid)
    if (IsSelfLoop(tid)) return tid;
  return 0;
}

float TransitionModel::GetSelfLoopLogProb(int32 ts) const {
  int32 tid = SelfLoopOf(ts);
  return tid ? log_probs_[tid] : -std::numeric_limits<float>::infinity();
}

float TransitionModel::GetTransitionLogProbIgnoringSelfLoops(int32 tid) const {
  int32 ts = id2state_[tid];
  int32 self = SelfLoopOf(ts);
  if (!self) return log_probs_[tid];
  LK_ASSERT(tid != self);
  double p_self = std::exp(static_cast<double>(log_probs_[self]));
  return log_probs_[tid] - static_cast<float>(std::log1p(-std::min(p_self, 1.0 - 1e-10)));
}

void TransitionModel::MleUpdate(const VectorD &stats,
                                const MleTransitionUpdateConfig &cfg,
                                double *objf_impr, double *count) {
  if (stats.size() != NumTransitionIds() + 1)
    LK_ERR << "TransitionModel::MleUpdate: stats have dimension "
           << stats.size() << ", expected " << NumTransitionIds() + 1;
  *objf_impr = 0.0;
  *count = 0.0;
  for (int32 ts = 1; ts <= NumTransitionStates(); ++ts) {
    int32 n = NumTransitionIndices(ts), first = state2id_[ts];
    double tcount = stats.segment(first, n).sum();
    *count += tcount;
    if (tcount < cfg.mincount || n == 1) continue;
    std::vector<double> p(n);
    for (int32 i = 0; i < n; ++i)
      p[i] = std::max(stats[first + i] / tcount, static_cast<double>(cfg.floor));
    double sum = 0.0;
    for (double x : p) sum += x;
    for (int32 i = 0; i < n; ++i) {
      double newlp = std::log(p[i] / sum);
      *objf_impr += stats[first + i] * (newlp - log_probs_[first + i]);
      log_probs_[first + i] = static_cast<float>(newlp);
    }
  }
}

void TransitionModel::Read(std::istream &is, bool binary) {
  ExpectToken(is, binary, "<TransitionModel>");
  topo_.Read(is, binary);
  std::string token;
  ReadToken(is, binary, &token);
  if (token != "<Triples>")
    LK_ERR << "TransitionModel: expected <Triples>, got " << token
           << " (models with separate forward and self-loop pdfs are not "
           << "supported)";
  int32 n;
  ReadBasicType(is, binary, &n);
  if (n < 0 || n > (1 << 26)) LK_ERR << "TransitionModel: bad size " << n;
  tuples_.resize(n);
  for (Tuple &t : tuples_) {
    ReadBasicType(is, binary, &t.phone);
    ReadBasicType(is, binary, &t.hmm_state);
    ReadBasicType(is, binary, &t.pdf);
  }
  ExpectToken(is, binary, "</Triples>");
  for (int32 i = 1; i < n; ++i)
    if (!(tuples_[i - 1] < tuples_[i]))
      LK_ERR << "TransitionModel: triples are not sorted and unique";
  ComputeDerived();
  ExpectToken(is, binary, "<LogProbs>");
  ReadKaldiVector(is, binary, &log_probs_);
  ExpectToken(is, binary, "</LogProbs>");
  ExpectToken(is, binary, "</TransitionModel>");
  if (log_probs_.size() != NumTransitionIds() + 1)
    LK_ERR << "TransitionModel: " << log_probs_.size()
           << " log-probabilities, expected " << NumTransitionIds() + 1;
}

void TransitionModel::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<TransitionModel>");
  if (!binary) os << "\n";
  topo_.Write(os, binary);
  WriteToken(os, binary, "<Triples>");
  WriteBasicType(os, binary, static_cast<int32>(tuples_.size()));
  if (!binary) os << "\n";
  for (const Tuple &t : tuples_) {
    WriteBasicType(os, binary, t.phone);
    WriteBasicType(os, binary, t.hmm_state);
    WriteBasicType(os, binary, t.pdf);
    if (!binary) os << "\n";
  }
  WriteToken(os, binary, "</Triples>");
  if (!binary) os << "\n";
  WriteToken(os, binary, "<LogProbs>");
  if (!binary) os << "\n";
  WriteKaldiVector(os, binary, log_probs_);
  WriteToken(os, binary, "</LogProbs>");
  if (!binary) os << "\n";
  WriteToken(os, binary, "</TransitionModel>");
  if (!binary) os << "\n";
}

bool SplitToPhones(const TransitionModel &trans_model,
                   const std::vector<int32> &alignment,
                   std::vector<std::vector<int32>> *split) {
  split->clear();
  std::vector<int32> cur;
  for (int32 tid : alignment) {
    if (!trans_model.IsTransitionId(tid)) return false;
    if (!cur.empty() &&
        trans_model.TransitionIdToPhone(tid) !=
            trans_model.TransitionIdToPhone(cur.back()))
      return false;  // a phone changed without passing its final state
    if (cur.empty() && trans_model.TransitionIdToHmmState(tid) != 0)
      return false;  // a phone must start in its entry state
    cur.push_back(tid);
    if (trans_model.IsFinal(tid)) {
      split->push_back(cur);
      cur.clear();
    }
  }
  if (!cur.empty()) {
    split->push_back(cur);
    return false;
  }
  return true;
}

std::vector<bool> SilencePdfs(const TransitionModel &trans_model,
                              const std::vector<int32> &silence_phones,
                              int32 *num_shared) {
  const std::vector<int32> &phones = trans_model.GetPhones();
  for (int32 p : silence_phones)
    if (!std::binary_search(phones.begin(), phones.end(), p))
      LK_ERR << "silence phone " << p << " is not a phone of the model's "
             << "topology";
  const std::set<int32> sil(silence_phones.begin(), silence_phones.end());
  const int32 P = trans_model.NumPdfs();
  std::vector<char> used_sil(P, 0), used_other(P, 0);
  for (int32 ts = 1; ts <= trans_model.NumTransitionStates(); ts++) {
    const TransitionModel::Tuple &tu = trans_model.TransitionStateToTuple(ts);
    (sil.count(tu.phone) ? used_sil : used_other)[tu.pdf] = 1;
  }
  std::vector<bool> is_sil(P, false);
  int32 shared = 0;
  for (int32 p = 0; p < P; p++) {
    is_sil[p] = used_sil[p] && !used_other[p];
    if (used_sil[p] && used_other[p]) shared++;
  }
  if (num_shared) *num_shared = shared;
  return is_sil;
}

}  // namespace lipkit
