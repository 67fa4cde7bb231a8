// seq/phone-lm.h -- a phone n-gram language model estimated from phone
// sequences (ali-to-phones output), for the denominator graph of
// lattice-free sequence training.
//
// Smoothing is interpolated absolute discounting: with c(h) the count of
// history h, c(h, w) of w after h and N1+(h) the number of distinct words
// seen after h,
//   P(w | h) = max(c(h, w) - D, 0) / c(h) + D N1+(h) / c(h) P(w | h'),
// where h' drops the oldest phone of h; the empty history interpolates with
// the uniform distribution over the vocabulary (phones seen and </s>), and a
// history never seen is replaced by h'.  Every distribution sums to one.
//
// States are the histories seen in training (of at most order - 1 tokens,
// "<s>" being token 0 at the start); the state after (h, w) is the longest
// seen suffix of h w, which gives the same probabilities as h w itself.
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_SEQ_PHONE_LM_H_
#define LIPKIT_SEQ_PHONE_LM_H_

#include <string>
#include <vector>

#include "base/types.h"
#include "util/options-itf.h"

namespace lipkit {

struct PhoneLmOptions {
  int32 order = 3;        ///< n of the n-gram (1 = unigram)
  double discount = 0.5;  ///< absolute discount D, in (0, 1)
  void Register(OptionsItf *opts);
  void Validate() const;
  std::string ToString() const;
};

class PhoneLm {
 public:
  /// Token id of the end of a sentence in LogProb / NextState.
  static constexpr int32 kEos = 0;

  /// Estimates from phone sequences (phone ids > 0; empty sequences are
  /// skipped).  Throws if a phone id is <= 0 or nothing is left.
  void Estimate(const std::vector<std::vector<int32>> &sequences,
                const PhoneLmOptions &opts);

  int32 NumStates() const { return static_cast<int32>(states_.size()); }
  int32 StartState() const { return start_; }
  int32 Order() const { return order_; }
  /// Phones of the vocabulary (seen in training), sorted.
  const std::vector<int32> &Phones() const { return phones_; }
  /// log P(w | state) for a phone of Phones() or kEos; -inf for other ids.
  double LogProb(int32 state, int32 w) const;
  /// The state after phone `phone` in `state` (phone in Phones()).
  int32 NextState(int32 state, int32 phone) const;
  /// The history of a state (oldest first; 0 stands for <s>).
  const std::vector<int32> &History(int32 state) const {
    return states_[state].history;
  }
  /// Per-phone perplexity of sequences (every token and </s> counted);
  /// phones outside the vocabulary have probability 0 (infinite result).
  double Perplexity(const std::vector<std::vector<int32>> &sequences) const;

 private:
  struct State {
    std::vector<int32> history;
    std::vector<double> log_prob;  // by token index (0 = </s>, i = phones_[i-1])
    std::vector<int32> next;       // by token index; -1 for </s>
  };
  int32 TokenIndex(int32 w) const;
  int32 order_ = 0;
  int32 start_ = 0;
  std::vector<int32> phones_;
  std::vector<int32> phone2index_;  // phone id -> token index, -1 if none
  std::vector<State> states_;
};

}  // namespace lipkit

#endif  // LIPKIT_SEQ_PHONE_LM_H_
