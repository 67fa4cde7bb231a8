// bsc/bsc-retarget.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "bsc/bsc-retarget.h"

#include <cmath>
#include <vector>

#include "base/log.h"
#include "util/kaldi-io.h"

namespace lipkit {

void RetargetOptions::Register(OptionsItf *opts) {
  opts->Register("clamp", &clamp,
                 "Clamp the outputs to [--clamp-min, --clamp-max]");
  opts->Register("clamp-min", &clamp_min, "Lower bound of the outputs");
  opts->Register("clamp-max", &clamp_max, "Upper bound of the outputs");
}

void RetargetOptions::Validate() const {
  if (!std::isfinite(clamp_min) || !std::isfinite(clamp_max) ||
      !(clamp_min < clamp_max))
    LK_ERR << "--clamp-min must be below --clamp-max (both finite), got "
           << clamp_min << " and " << clamp_max;
}

RetargetMap RetargetMap::Read(const std::string &rxfilename) {
  return Parse(ReadWholeFile(rxfilename), PrintableRxfilename(rxfilename));
}

RetargetMap RetargetMap::Parse(const std::string &text,
                               const std::string &source) {
  RetargetMap map;
  map.table_ = WeightTable::Parse(text, source, "target", "source");
  std::vector<std::string> names;
  for (const WeightTableEntry &e : map.table_.entries) names.push_back(e.name);
  map.targets_ = BscNames(names, source);
  return map;
}

int32 RetargetMap::NumIdentity() const {
  int32 n = 0;
  for (const WeightTableEntry &e : table_.entries) n += e.terms.empty();
  return n;
}

MatrixD RetargetMap::Matrix(const BscNames &sources) const {
  MatrixD m = MatrixD::Zero(NumTargets(), sources.Dim());
  for (size_t t = 0; t < table_.entries.size(); ++t) {
    const WeightTableEntry &e = table_.entries[t];
    const std::string where = table_.Where(e);
    if (e.terms.empty()) {
      int32 c = sources.Index(e.name);
      if (c < 0) {
        int32 k = sources.IndexIgnoreCase(e.name);
        std::string hint =
            k >= 0 ? " (did you mean '" + sources.Name(k) + "'?)" : "";
        LK_ERR << where << ": target '" << e.name
               << "' has no sources and is not a source name" << hint
               << ", so it cannot copy one: it is not among the "
               << sources.Dim() << " names of " << sources.Source();
      }
      m(t, c) = 1.0;
      continue;
    }
    for (const auto &term : e.terms) {
      int32 c = sources.Index(term.first);
      if (c < 0) {
        int32 k = sources.IndexIgnoreCase(term.first);
        std::string hint =
            k >= 0 ? " (did you mean '" + sources.Name(k) + "'?)" : "";
        LK_ERR << where << ": target '" << e.name << "': unknown source '"
               << term.first << "'" << hint << "; it is not among the "
               << sources.Dim() << " names of " << sources.Source();
      }
      m(t, c) = term.second;
    }
  }
  return m;
}

void Retarget(const MatrixD &map, const RetargetOptions &opts,
              const BscNames &names, const MatrixF &in, MatrixF *out,
              int64 *num_clamped) {
  if (in.cols() != map.cols())
    LK_ERR << in.cols() << " columns, but the map is for " << map.cols();
  for (Eigen::Index t = 0; t < in.rows(); ++t)
    for (Eigen::Index c = 0; c < in.cols(); ++c)
      if (!std::isfinite(in(t, c)))
        LK_ERR << "non-finite value " << in(t, c) << " at frame " << t
               << ", column " << c << " ("
               << (c < names.Dim() ? names.Name(static_cast<int32>(c)) : "?")
               << ")";
  MatrixD o = in.cast<double>() * map.transpose();
  int64 clamped = 0;
  if (opts.clamp) {
    for (Eigen::Index i = 0; i < o.size(); ++i) {
      double &v = o.data()[i];
      if (v < opts.clamp_min) {
        v = opts.clamp_min;
        ++clamped;
      } else if (v > opts.clamp_max) {
        v = opts.clamp_max;
        ++clamped;
      }
    }
  }
  *out = o.cast<float>();
  if (num_clamped) *num_clamped += clamped;
}

}  // namespace lipkit
