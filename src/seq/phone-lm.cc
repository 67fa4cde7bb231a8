// seq/phone-lm.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "seq/phone-lm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "base/log.h"

namespace lipkit {

void PhoneLmOptions::Register(OptionsItf *opts) {
  opts->Register("lm-order", &order,
                 "Order of the phone n-gram of the denominator graph");
  opts->Register("lm-discount", &discount,
                 "Absolute discount of the phone n-gram, in (0, 1)");
}

void PhoneLmOptions::Validate() const {
  if (order < 1 || order > 6)
    LK_ERR << "--lm-order must be in [1, 6], got " << order;
  if (!(discount > 0 && discount < 1))
    LK_ERR << "--lm-discount must be in (0, 1), got " << discount;
}

std::string PhoneLmOptions::ToString() const {
  std::ostringstream os;
  os << "--lm-order=" << order << " --lm-discount=" << discount;
  return os.str();
}

int32 PhoneLm::TokenIndex(int32 w) const {
  if (w == kEos) return 0;
  if (w < 0 || w >= static_cast<int32>(phone2index_.size())) return -1;
  return phone2index_[w];
}

void PhoneLm::Estimate(const std::vector<std::vector<int32>> &sequences,
                       const PhoneLmOptions &opts) {
  opts.Validate();
  order_ = opts.order;
  phones_.clear();
  states_.clear();
  int32 max_phone = 0;
  size_t num_seqs = 0;
  for (const auto &seq : sequences) {
    for (int32 p : seq) {
      if (p <= 0) LK_ERR << "Phone n-gram: phone ids must be > 0, got " << p;
      phones_.push_back(p);
      max_phone = std::max(max_phone, p);
    }
    if (!seq.empty()) num_seqs++;
  }
  if (num_seqs == 0) LK_ERR << "Phone n-gram: no phone sequences to estimate from";
  std::sort(phones_.begin(), phones_.end());
  phones_.erase(std::unique(phones_.begin(), phones_.end()), phones_.end());
  phone2index_.assign(max_phone + 1, -1);
  for (size_t i = 0; i < phones_.size(); i++) phone2index_[phones_[i]] = i + 1;
  const int32 vocab = phones_.size() + 1;  // phones and </s>

  // counts[h][token index]; histories hold <s> as 0 and phone ids.
  struct Counts {
    std::vector<double> c;
    double total = 0.0;
  };
  std::map<std::vector<int32>, Counts> counts;
  std::vector<int32> toks;
  for (const auto &seq : sequences) {
    if (seq.empty()) continue;
    toks.assign(1, 0);
    for (size_t i = 0; i <= seq.size(); i++) {
      const int32 w = i < seq.size() ? TokenIndex(seq[i]) : 0;
      for (int32 k = 0; k < order_ && k <= static_cast<int32>(toks.size());
           k++) {
        std::vector<int32> h(toks.end() - k, toks.end());
        Counts &cnt = counts[h];
        if (cnt.c.empty()) cnt.c.assign(vocab, 0.0);
        cnt.c[w] += 1.0;
        cnt.total += 1.0;
      }
      if (i < seq.size()) toks.push_back(seq[i]);
    }
  }

  // Shorter histories first: every suffix of a seen history is seen (it is
  // the shorter context of the same position), so the lower-order
  // distribution a history interpolates with is always ready.
  std::map<std::vector<int32>, int32> index;
  std::vector<const std::pair<const std::vector<int32>, Counts> *> by_len;
  for (const auto &kv : counts) by_len.push_back(&kv);
  std::stable_sort(by_len.begin(), by_len.end(), [](auto *a, auto *b) {
    return a->first.size() < b->first.size();
  });
  const double d = opts.discount;
  for (auto *kv : by_len) {
    const std::vector<int32> &h = kv->first;
    const Counts &cnt = kv->second;
    State st;
    st.history = h;
    std::vector<double> lower(vocab, 1.0 / vocab);
    if (!h.empty()) {
      auto it = index.find(std::vector<int32>(h.begin() + 1, h.end()));
      LK_ASSERT(it != index.end());
      for (int32 w = 0; w < vocab; w++)
        lower[w] = std::exp(states_[it->second].log_prob[w]);
    }
    int32 distinct = 0;
    for (int32 w = 0; w < vocab; w++) distinct += cnt.c[w] > 0;
    const double backoff = d * distinct / cnt.total;
    st.log_prob.resize(vocab);
    for (int32 w = 0; w < vocab; w++)
      st.log_prob[w] = std::log(std::max(cnt.c[w] - d, 0.0) / cnt.total +
                                backoff * lower[w]);
    index[h] = states_.size();
    states_.push_back(std::move(st));
  }
  // Successor states: the longest seen suffix of h w.
  for (State &st : states_) {
    st.next.assign(vocab, -1);
    for (int32 w = 1; w < vocab; w++) {
      std::vector<int32> g = st.history;
      g.push_back(phones_[w - 1]);
      if (static_cast<int32>(g.size()) > order_ - 1)
        g.erase(g.begin(), g.end() - (order_ - 1));
      auto it = index.find(g);
      while (it == index.end()) {
        g.erase(g.begin());
        it = index.find(g);
      }
      st.next[w] = it->second;
    }
  }
  std::vector<int32> start;
  if (order_ > 1) start.push_back(0);
  start_ = index.at(start);
}

double PhoneLm::LogProb(int32 state, int32 w) const {
  LK_ASSERT(state >= 0 && state < NumStates());
  const int32 i = TokenIndex(w);
  if (i < 0) return -std::numeric_limits<double>::infinity();
  return states_[state].log_prob[i];
}

int32 PhoneLm::NextState(int32 state, int32 phone) const {
  LK_ASSERT(state >= 0 && state < NumStates());
  const int32 i = TokenIndex(phone);
  LK_ASSERT(i > 0);
  return states_[state].next[i];
}

double PhoneLm::Perplexity(
    const std::vector<std::vector<int32>> &sequences) const {
  double logp = 0.0;
  int64 n = 0;
  for (const auto &seq : sequences) {
    if (seq.empty()) continue;
    int32 s = start_;
    for (int32 p : seq) {
      logp += LogProb(s, p);
      n++;
      if (TokenIndex(p) <= 0) return std::numeric_limits<double>::infinity();
      s = NextState(s, p);
    }
    logp += LogProb(s, kEos);
    n++;
  }
  return n > 0 ? std::exp(-logp / n) : 0.0;
}

}  // namespace lipkit
