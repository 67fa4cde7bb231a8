// hmm/tree-accu.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "hmm/tree-accu.h"

#include <algorithm>
#include <sstream>

#include "base/log.h"
#include "util/text-utils.h"

namespace lipkit {

void AccumulateTreeStatsOptions::Register(OptionsItf *opts) {
  opts->Register("context-width", &context_width,
                 "Context window size (phones)");
  opts->Register("central-position", &central_position,
                 "Central position in the context window (0-based)");
  opts->Register("ci-phones", &ci_phones,
                 "Colon-separated list of context-independent phones, e.g. 1:2:3");
  opts->Register("var-floor", &var_floor,
                 "Variance floor of the tree statistics (used in tree building)");
}

void AccumulateTreeStatsOptions::Validate() const {
  if (context_width < 1)
    LK_ERR << "--context-width must be >= 1, got " << context_width;
  if (central_position < 0 || central_position >= context_width)
    LK_ERR << "--central-position must be in [0, " << context_width
           << "), got " << central_position;
  if (!(var_floor >= 0.0f)) LK_ERR << "--var-floor must be >= 0, got " << var_floor;
  CiPhones();
}

std::string AccumulateTreeStatsOptions::ToString() const {
  std::ostringstream os;
  os << "context-width=" << context_width << " central-position="
     << central_position << " ci-phones=" << ci_phones
     << " var-floor=" << var_floor;
  return os.str();
}

std::vector<int32> AccumulateTreeStatsOptions::CiPhones() const {
  std::vector<int32> out;
  if (ci_phones.empty()) return out;
  std::vector<std::string> f;
  SplitStringToVector(ci_phones, ":", false, &f);
  for (const auto &s : f) {
    int32 p;
    if (!ConvertStringToInteger(s, &p) || p <= 0)
      LK_ERR << "Bad --ci-phones '" << ci_phones
             << "' (expected positive phone ids separated by colons)";
    out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

EventType MakeTreeEvent(const std::vector<int32> &phones, int32 instance,
                        int32 pdf_class, int32 context_width,
                        int32 central_position,
                        const std::vector<int32> &ci_phones) {
  EventType event;
  event.emplace_back(kPdfClass, pdf_class);
  int32 central = phones[instance];
  bool ci = std::binary_search(ci_phones.begin(), ci_phones.end(), central);
  for (int32 j = 0; j < context_width; ++j) {
    if (ci && j != central_position) continue;
    int32 idx = instance + j - central_position;
    int32 p = (idx >= 0 && idx < static_cast<int32>(phones.size())) ? phones[idx] : 0;
    event.emplace_back(j, p);
  }
  return event;
}

bool AccumulateTreeStats(const TransitionModel &trans_model,
                         const AccumulateTreeStatsOptions &opts,
                         const std::vector<int32> &ci_phones,
                         const std::vector<int32> &alignment,
                         const MatrixF &feats, TreeStatsAccumulator *acc,
                         std::string *error) {
  LK_ASSERT(static_cast<Eigen::Index>(alignment.size()) == feats.rows());
  std::vector<std::vector<int32>> split;
  for (int32 tid : alignment)
    if (!trans_model.IsTransitionId(tid)) {
      std::ostringstream os;
      os << "transition-id " << tid << " is out of range [1, "
         << trans_model.NumTransitionIds() << "]";
      *error = os.str();
      return false;
    }
  if (!SplitToPhones(trans_model, alignment, &split)) {
    *error = "the alignment does not split into whole phones";
    return false;
  }
  std::vector<int32> phones;
  for (const auto &seg : split) phones.push_back(trans_model.TransitionIdToPhone(seg[0]));
  const HmmTopology &topo = trans_model.GetTopo();
  const int32 dim = static_cast<int32>(feats.cols());
  int32 frame = 0;
  for (size_t i = 0; i < split.size(); ++i) {
    const HmmTopology::TopologyEntry &entry = topo.TopologyForPhone(phones[i]);
    for (int32 tid : split[i]) {
      int32 pdf_class = entry[trans_model.TransitionIdToHmmState(tid)].pdf_class;
      EventType event = MakeTreeEvent(phones, static_cast<int32>(i), pdf_class,
                                      opts.context_width, opts.central_position,
                                      ci_phones);
      acc->StatsFor(event, dim, opts.var_floor).AddFrame(feats.row(frame).data(), 1.0);
      ++frame;
    }
  }
  return true;
}

}  // namespace lipkit
