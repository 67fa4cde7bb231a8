// hmm/hmm-topology.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/hmm-topology.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "base/log.h"
#include "util/io-funcs.h"
#include "util/text-utils.h"

namespace lipkit {

void HmmTopology::Init(const std::vector<std::vector<int32>> &phones_per_entry,
                       const std::vector<TopologyEntry> &entries) {
  LK_ASSERT(phones_per_entry.size() == entries.size());
  phones_.clear();
  phone2idx_.clear();
  entries_ = entries;
  for (size_t e = 0; e < entries.size(); ++e) {
    for (int32 p : phones_per_entry[e]) {
      if (p <= 0) LK_ERR << "HmmTopology: phone ids must be positive, got " << p;
      if (p >= static_cast<int32>(phone2idx_.size())) phone2idx_.resize(p + 1, -1);
      if (phone2idx_[p] != -1)
        LK_ERR << "HmmTopology: phone " << p << " is in two topology entries";
      phone2idx_[p] = static_cast<int32>(e);
      phones_.push_back(p);
    }
  }
  std::sort(phones_.begin(), phones_.end());
  Check();
}

void HmmTopology::Check() const {
  if (entries_.empty()) LK_ERR << "HmmTopology: no topology entries";
  for (size_t e = 0; e < entries_.size(); ++e) {
    const TopologyEntry &entry = entries_[e];
    int32 n = static_cast<int32>(entry.size());
    if (n < 2)
      LK_ERR << "HmmTopology: entry " << e << " needs at least one emitting "
             << "state and a final state, has " << n << " states";
    for (int32 s = 0; s < n; ++s) {
      const HmmState &st = entry[s];
      if (s == n - 1) {
        if (st.pdf_class != -1 || !st.transitions.empty())
          LK_ERR << "HmmTopology: entry " << e << ": the last state " << s
                 << " must be final (no PdfClass, no transitions)";
        continue;
      }
      if (st.pdf_class < 0)
        LK_ERR << "HmmTopology: entry " << e << ", state " << s
               << ": only the last state may be non-emitting";
      if (st.transitions.empty())
        LK_ERR << "HmmTopology: entry " << e << ", state " << s
               << " has no transitions";
      double sum = 0.0;
      for (size_t t = 0; t < st.transitions.size(); ++t) {
        int32 dest = st.transitions[t].first;
        if (dest < 0 || dest >= n)
          LK_ERR << "HmmTopology: entry " << e << ", state " << s
                 << ": transition to nonexistent state " << dest;
        for (size_t u = 0; u < t; ++u)
          if (st.transitions[u].first == dest)
            LK_ERR << "HmmTopology: entry " << e << ", state " << s
                   << ": two transitions to state " << dest;
        if (!(st.transitions[t].second > 0.0f))
          LK_ERR << "HmmTopology: entry " << e << ", state " << s
                 << ": transition probability must be positive";
        sum += st.transitions[t].second;
      }
      if (std::fabs(sum - 1.0) > 0.1)
        LK_WARN << "HmmTopology: entry " << e << ", state " << s
                << ": transition probabilities sum to " << sum;
    }
  }
  for (int32 p : phones_)
    if (MinLength(p) < 1)
      LK_ERR << "HmmTopology: the final state of phone " << p
             << " cannot be reached from state 0";
}

const HmmTopology::TopologyEntry &HmmTopology::TopologyForPhone(
    int32 phone) const {
  if (!IsPhone(phone)) LK_ERR << "HmmTopology: no topology for phone " << phone;
  return entries_[phone2idx_[phone]];
}

int32 HmmTopology::NumPdfClasses(int32 phone) const {
  const TopologyEntry &entry = TopologyForPhone(phone);
  int32 m = -1;
  for (const HmmState &s : entry) m = std::max(m, s.pdf_class);
  return m + 1;
}

int32 HmmTopology::MinLengthOfEntry(const TopologyEntry &entry) {
  // Breadth-first search from state 0; each step through an emitting state
  // costs one frame.  Returns -1 if the final state is unreachable.
  int32 n = static_cast<int32>(entry.size());
  std::vector<int32> dist(n, -1);
  std::deque<int32> queue;
  dist[0] = 0;
  queue.push_back(0);
  while (!queue.empty()) {
    int32 s = queue.front();
    queue.pop_front();
    for (const auto &tr : entry[s].transitions) {
      if (dist[tr.first] == -1) {
        dist[tr.first] = dist[s] + 1;
        queue.push_back(tr.first);
      }
    }
  }
  return dist[n - 1];
}

int32 HmmTopology::MinLength(int32 phone) const {
  return MinLengthOfEntry(TopologyForPhone(phone));
}

bool HmmTopology::operator==(const HmmTopology &other) const {
  if (phones_ != other.phones_ || phone2idx_ != other.phone2idx_ ||
      entries_.size() != other.entries_.size())
    return false;
  for (size_t e = 0; e < entries_.size(); ++e) {
    if (entries_[e].size() != other.entries_[e].size()) return false;
    for (size_t s = 0; s < entries_[e].size(); ++s) {
      const HmmState &a = entries_[e][s], &b = other.entries_[e][s];
      if (a.pdf_class != b.pdf_class || a.transitions != b.transitions)
        return false;
    }
  }
  return true;
}

void HmmTopology::Read(std::istream &is, bool binary) {
  ExpectToken(is, binary, "<Topology>");
  std::vector<std::vector<int32>> phones_per_entry;
  std::vector<TopologyEntry> entries;
  if (!binary) {
    std::string token;
    while (true) {
      ReadToken(is, false, &token);
      if (token == "</Topology>") break;
      if (token != "<TopologyEntry>")
        LK_ERR << "HmmTopology: expected <TopologyEntry> or </Topology>, got "
               << token;
      ExpectToken(is, false, "<ForPhones>");
      std::vector<int32> phones;
      while (true) {
        ReadToken(is, false, &token);
        if (token == "</ForPhones>") break;
        int32 p;
        if (!ConvertStringToInteger(token, &p))
          LK_ERR << "HmmTopology: bad phone id '" << token << "' in <ForPhones>";
        phones.push_back(p);
      }
      TopologyEntry entry;
      while (true) {
        ReadToken(is, false, &token);
        if (token == "</TopologyEntry>") break;
        if (token != "<State>")
          LK_ERR << "HmmTopology: expected <State>, got " << token;
        int32 id;
        ReadBasicType(is, false, &id);
        if (id != static_cast<int32>(entry.size()))
          LK_ERR << "HmmTopology: states must be numbered 0, 1, ... in order; "
                 << "expected " << entry.size() << ", got " << id;
        HmmState state;
        while (true) {
          ReadToken(is, false, &token);
          if (token == "</State>") break;
          if (token == "<PdfClass>") {
            ReadBasicType(is, false, &state.pdf_class);
          } else if (token == "<Transition>") {
            int32 dest;
            float prob;
            ReadBasicType(is, false, &dest);
            ReadBasicType(is, false, &prob);
            state.transitions.emplace_back(dest, prob);
          } else if (token == "<Final>") {
            // Kaldi's optional final-probability token on a state; the
            // final state itself is what ends a phone here.
            float f;
            ReadBasicType(is, false, &f);
          } else {
            LK_ERR << "HmmTopology: unexpected token " << token
                   << " in <State> " << id
                   << " (only <PdfClass> and <Transition> are supported)";
          }
        }
        entry.push_back(state);
      }
      phones_per_entry.push_back(phones);
      entries.push_back(entry);
    }
  } else {
    std::vector<int32> phones, phone2idx;
    ReadIntegerVector(is, true, &phones);
    ReadIntegerVector(is, true, &phone2idx);
    int32 num_entries;
    ReadBasicType(is, true, &num_entries);
    if (num_entries <= 0 || num_entries > 100000)
      LK_ERR << "HmmTopology: bad number of entries " << num_entries;
    entries.resize(num_entries);
    phones_per_entry.resize(num_entries);
    for (int32 e = 0; e < num_entries; ++e) {
      int32 num_states;
      ReadBasicType(is, true, &num_states);
      if (num_states <= 0 || num_states > 10000)
        LK_ERR << "HmmTopology: bad number of states " << num_states;
      entries[e].resize(num_states);
      for (int32 s = 0; s < num_states; ++s) {
        HmmState &st = entries[e][s];
        ReadBasicType(is, true, &st.pdf_class);
        int32 num_tr;
        ReadBasicType(is, true, &num_tr);
        if (num_tr < 0 || num_tr > num_states)
          LK_ERR << "HmmTopology: bad number of transitions " << num_tr;
        st.transitions.resize(num_tr);
        for (auto &tr : st.transitions) {
          ReadBasicType(is, true, &tr.first);
          ReadBasicType(is, true, &tr.second);
        }
      }
    }
    for (int32 p : phones) {
      if (p <= 0 || p >= static_cast<int32>(phone2idx.size()) ||
          phone2idx[p] < 0 || phone2idx[p] >= num_entries)
        LK_ERR << "HmmTopology: inconsistent phone table for phone " << p;
      phones_per_entry[phone2idx[p]].push_back(p);
    }
    ExpectToken(is, true, "</Topology>");
  }
  Init(phones_per_entry, entries);
}

void HmmTopology::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "<Topology>");
  if (!binary) {
    os << "\n";
    for (size_t e = 0; e < entries_.size(); ++e) {
      os << "<TopologyEntry>\n<ForPhones>\n";
      bool first = true;
      for (int32 p : phones_)
        if (phone2idx_[p] == static_cast<int32>(e)) {
          os << (first ? "" : " ") << p;
          first = false;
        }
      os << "\n</ForPhones>\n";
      for (size_t s = 0; s < entries_[e].size(); ++s) {
        const HmmState &st = entries_[e][s];
        os << "<State> " << s << " ";
        if (st.pdf_class != -1) os << "<PdfClass> " << st.pdf_class << " ";
        for (const auto &tr : st.transitions)
          os << "<Transition> " << tr.first << " " << tr.second << " ";
        os << "</State>\n";
      }
      os << "</TopologyEntry>\n";
    }
  } else {
    WriteIntegerVector(os, true, phones_);
    WriteIntegerVector(os, true, phone2idx_);
    WriteBasicType(os, true, static_cast<int32>(entries_.size()));
    for (const TopologyEntry &entry : entries_) {
      WriteBasicType(os, true, static_cast<int32>(entry.size()));
      for (const HmmState &st : entry) {
        WriteBasicType(os, true, st.pdf_class);
        WriteBasicType(os, true, static_cast<int32>(st.transitions.size()));
        for (const auto &tr : st.transitions) {
          WriteBasicType(os, true, tr.first);
          WriteBasicType(os, true, tr.second);
        }
      }
    }
  }
  WriteToken(os, binary, "</Topology>");
  if (!binary) os << "\n";
}

HmmTopology MakeStandardTopology(const std::vector<int32> &phones,
                                 const std::vector<int32> &silence_phones) {
  std::vector<std::vector<int32>> phones_per_entry;
  std::vector<HmmTopology::TopologyEntry> entries;
  if (!phones.empty()) {
    HmmTopology::TopologyEntry e(4);
    for (int32 s = 0; s < 3; ++s) {
      e[s].pdf_class = s;
      e[s].transitions = {{s, 0.75f}, {s + 1, 0.25f}};
    }
    phones_per_entry.push_back(phones);
    entries.push_back(e);
  }
  if (!silence_phones.empty()) {
    HmmTopology::TopologyEntry e(6);
    for (int32 s = 0; s < 5; ++s) e[s].pdf_class = s;
    for (int32 d = 0; d < 4; ++d) e[0].transitions.push_back({d, 0.25f});
    for (int32 s = 1; s < 4; ++s)
      for (int32 d = 1; d < 5; ++d) e[s].transitions.push_back({d, 0.25f});
    e[4].transitions = {{4, 0.75f}, {5, 0.25f}};
    phones_per_entry.push_back(silence_phones);
    entries.push_back(e);
  }
  HmmTopology topo;
  topo.Init(phones_per_entry, entries);
  return topo;
}

}  // namespace lipkit
