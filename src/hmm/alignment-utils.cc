// hmm/alignment-utils.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/alignment-utils.h"

#include <cmath>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void ReadTransitionModel(const std::string &rxfilename, TransitionModel *tm) {
  bool binary;
  Input in(rxfilename, &binary);
  try {
    tm->Read(in.Stream(), binary);
  } catch (const Error &e) {
    LK_ERR << "Reading transition model from "
           << PrintableRxfilename(rxfilename) << ": " << e.message();
  }
}

bool CheckAlignment(const TransitionModel &tm, const std::vector<int32> &ali,
                    std::string *error) {
  for (size_t t = 0; t < ali.size(); ++t)
    if (!tm.IsTransitionId(ali[t])) {
      *error = "frame " + std::to_string(t) + " has " + std::to_string(ali[t]) +
               ", not a transition-id (1.." +
               std::to_string(tm.NumTransitionIds()) + ")";
      return false;
    }
  return true;
}

bool AlignmentToPhones(const TransitionModel &tm, const std::vector<int32> &ali,
                       std::vector<std::pair<int32, int32>> *phone_lengths) {
  std::vector<std::vector<int32>> split;
  bool ok = SplitToPhones(tm, ali, &split);
  phone_lengths->clear();
  for (const auto &s : split)
    phone_lengths->emplace_back(tm.TransitionIdToPhone(s[0]),
                                static_cast<int32>(s.size()));
  return ok;
}

bool SameTopologyStructure(const HmmTopology &a, const HmmTopology &b,
                           std::string *why) {
  if (a.GetPhones() != b.GetPhones()) {
    *why = "the phone sets differ (" + std::to_string(a.GetPhones().size()) +
           " and " + std::to_string(b.GetPhones().size()) + " phones)";
    return false;
  }
  for (int32 phone : a.GetPhones()) {
    const HmmTopology::TopologyEntry &ea = a.TopologyForPhone(phone),
                                     &eb = b.TopologyForPhone(phone);
    std::string what;
    if (ea.size() != eb.size()) {
      what = std::to_string(ea.size()) + " and " + std::to_string(eb.size()) +
             " states";
    } else {
      for (size_t s = 0; s < ea.size() && what.empty(); ++s) {
        if (ea[s].pdf_class != eb[s].pdf_class) {
          what = "state " + std::to_string(s) + " has pdf classes " +
                 std::to_string(ea[s].pdf_class) + " and " +
                 std::to_string(eb[s].pdf_class);
          break;
        }
        bool same = ea[s].transitions.size() == eb[s].transitions.size();
        for (size_t i = 0; same && i < ea[s].transitions.size(); ++i)
          same = ea[s].transitions[i].first == eb[s].transitions[i].first;
        if (!same) what = "state " + std::to_string(s) + " has other transitions";
      }
    }
    if (!what.empty()) {
      *why = "phone " + std::to_string(phone) + ": " + what;
      return false;
    }
  }
  return true;
}

bool ConvertAlignment(const TransitionModel &old_tm,
                      const TransitionModel &new_tm,
                      const ContextDependency &new_tree,
                      const std::vector<int32> &old_alignment,
                      std::vector<int32> *new_alignment, std::string *error) {
  new_alignment->clear();
  if (!CheckAlignment(old_tm, old_alignment, error)) return false;
  std::vector<std::vector<int32>> split;
  if (!SplitToPhones(old_tm, old_alignment, &split)) {
    size_t done = 0;
    for (size_t i = 0; i + 1 < split.size(); ++i) done += split[i].size();
    *error = "the alignment does not split into whole phones (after " +
             std::to_string(split.empty() ? 0 : split.size() - 1) +
             " phones, at frame " + std::to_string(done) + ")";
    return false;
  }
  const int32 n = new_tree.ContextWidth(), p = new_tree.CentralPosition();
  const int32 num_phones = static_cast<int32>(split.size());
  std::vector<int32> phones(num_phones);
  for (int32 i = 0; i < num_phones; ++i)
    phones[i] = old_tm.TransitionIdToPhone(split[i][0]);
  const HmmTopology &topo = new_tm.GetTopo();
  std::vector<int32> window(n);
  new_alignment->reserve(old_alignment.size());
  for (int32 i = 0; i < num_phones; ++i) {
    for (int32 k = 0; k < n; ++k) {
      int32 j = i + k - p;
      window[k] = (j >= 0 && j < num_phones) ? phones[j] : 0;
    }
    const int32 phone = phones[i];
    if (!topo.IsPhone(phone)) {
      *error = "phone " + std::to_string(phone) +
               " is not in the new model's topology";
      return false;
    }
    const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phone);
    for (int32 tid : split[i]) {
      int32 hmm_state = old_tm.TransitionIdToHmmState(tid);
      int32 index = old_tm.TransitionIdToTransitionIndex(tid);
      if (hmm_state + 1 >= static_cast<int32>(entry.size())) {
        *error = "phone " + std::to_string(phone) + " has no hmm-state " +
                 std::to_string(hmm_state) + " in the new topology";
        return false;
      }
      int32 pdf;
      if (!new_tree.Compute(window, entry[hmm_state].pdf_class, &pdf)) {
        std::ostringstream os;
        os << "the new tree has no pdf for phone " << phone << " pdf class "
           << entry[hmm_state].pdf_class << " in context (";
        for (int32 k = 0; k < n; ++k) os << (k ? " " : "") << window[k];
        os << ")";
        *error = os.str();
        return false;
      }
      int32 ts = new_tm.TupleToTransitionState(phone, hmm_state, pdf);
      if (ts < 0 || index >= new_tm.NumTransitionIndices(ts)) {
        *error = "the new model has no transition-state for phone " +
                 std::to_string(phone) + " hmm-state " +
                 std::to_string(hmm_state) + " pdf " + std::to_string(pdf) +
                 " (is the tree the new model's?)";
        return false;
      }
      new_alignment->push_back(new_tm.PairToTransitionId(ts, index));
    }
  }
  return true;
}

namespace {
bool IsIntegerRate(double r) {
  return r >= 1.0 && r <= 1.0e7 && r == std::floor(r);
}
}  // namespace

int64 ResampledLength(int64 num_frames, double in_rate, double out_rate) {
  LK_ASSERT(in_rate > 0.0 && out_rate > 0.0 && num_frames >= 0);
  if (IsIntegerRate(in_rate) && IsIntegerRate(out_rate)) {
    // Output frames j with (2j + 1) * in < 2 * T * out.
    int64 in = static_cast<int64>(in_rate), out = static_cast<int64>(out_rate);
    int64 num = 2 * num_frames * out - in;
    if (num <= 0) return 0;
    return (num + 2 * in - 1) / (2 * in);
  }
  int64 n = static_cast<int64>(std::floor(num_frames * out_rate / in_rate)) + 1;
  while (n > 0 && std::floor((n - 0.5L) * in_rate / out_rate) >= num_frames) --n;
  while (std::floor((n + 0.5L) * in_rate / out_rate) < num_frames) ++n;
  return n;
}

void ResampleAlignment(const std::vector<int32> &in, double in_rate,
                       double out_rate, std::vector<int32> *out) {
  if (!(in_rate > 0.0) || !(out_rate > 0.0))
    LK_ERR << "ResampleAlignment: frame rates must be positive, got "
           << in_rate << " and " << out_rate;
  const int64 T = static_cast<int64>(in.size());
  const int64 n = ResampledLength(T, in_rate, out_rate);
  out->resize(n);
  const bool exact = IsIntegerRate(in_rate) && IsIntegerRate(out_rate);
  const int64 ir = static_cast<int64>(in_rate), orate = static_cast<int64>(out_rate);
  for (int64 j = 0; j < n; ++j) {
    int64 i = exact ? ((2 * j + 1) * ir) / (2 * orate)
                    : static_cast<int64>(std::floor((j + 0.5L) * in_rate / out_rate));
    LK_ASSERT(i >= 0 && i < T);
    (*out)[j] = in[i];
  }
}

void ReadSymbolTable(const std::string &rxfilename,
                     std::map<int32, std::string> *id2sym) {
  Input in(rxfilename);
  std::string line;
  int32 line_no = 0;
  id2sym->clear();
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    int32 id;
    if (f.size() != 2 || !ConvertStringToInteger(f[1], &id) || id < 0)
      LK_ERR << "Symbol table " << PrintableRxfilename(rxfilename) << " line "
             << line_no << ": expected '<symbol> <id>', got '" << line << "'";
    (*id2sym)[id] = f[0];
  }
}

std::string FormatAlignment(const TransitionModel &tm,
                            const std::map<int32, std::string> &phone_names,
                            const std::string &key,
                            const std::vector<int32> &ali) {
  std::vector<std::vector<int32>> split;
  SplitToPhones(tm, ali, &split);
  std::string ids_line = key + "  ", phones_line = key + "  ";
  for (const auto &s : split) {
    std::ostringstream ss;
    ss << "[ ";
    for (int32 tid : s) ss << tid << " ";
    ss << "] ";
    std::string ids = ss.str();
    int32 phone = tm.TransitionIdToPhone(s[0]);
    auto it = phone_names.find(phone);
    std::string name =
        (it == phone_names.end() ? std::to_string(phone) : it->second) + " ";
    size_t len = std::max(ids.size(), name.size());
    ids.resize(len, ' ');
    name.resize(len, ' ');
    ids_line += ids;
    phones_line += name;
  }
  return ids_line + "\n" + phones_line + "\n\n";
}

}  // namespace lipkit
