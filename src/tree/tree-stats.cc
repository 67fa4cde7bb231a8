// tree/tree-stats.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "tree/tree-stats.h"

#include <cmath>
#include <sstream>

#include "base/log.h"
#include "matrix/kaldi-matrix.h"
#include "util/io-funcs.h"
#include "util/kaldi-io.h"

namespace lipkit {

void GaussStats::AddFrame(const float *frame, double weight) {
  count_ += weight;
  for (int32 d = 0; d < Dim(); ++d) {
    double v = frame[d];
    x_[d] += weight * v;
    x2_[d] += weight * v * v;
  }
}

void GaussStats::Add(const GaussStats &other) {
  if (other.Dim() == 0 && other.count_ == 0.0) return;
  if (Dim() == 0 && count_ == 0.0) {
    *this = other;
    return;
  }
  LK_ASSERT(other.Dim() == Dim());
  count_ += other.count_;
  x_ += other.x_;
  x2_ += other.x2_;
}

void GaussStats::Sub(const GaussStats &other) {
  LK_ASSERT(other.Dim() == Dim());
  count_ -= other.count_;
  x_ -= other.x_;
  x2_ -= other.x2_;
}

double GaussStats::Objf() const {
  // Counts a little below zero come from subtracting sums; they hold no data.
  if (count_ <= 0.0) return 0.0;
  const double kLog2Pi = std::log(2.0 * M_PI);
  double sum_log_var = 0.0;
  for (int32 d = 0; d < Dim(); ++d) {
    double mean = x_[d] / count_;
    double var = x2_[d] / count_ - mean * mean;
    if (var < var_floor_) var = var_floor_;
    sum_log_var += std::log(var);
  }
  return -0.5 * count_ * (Dim() * (1.0 + kLog2Pi) + sum_log_var);
}

void GaussStats::MeanVar(VectorD *mean, VectorD *var) const {
  LK_ASSERT(count_ > 0.0);
  *mean = x_ / count_;
  *var = x2_ / count_ - mean->cwiseProduct(*mean);
  for (int32 d = 0; d < Dim(); ++d)
    if ((*var)[d] < var_floor_) (*var)[d] = var_floor_;
}

void GaussStats::Write(std::ostream &os, bool binary) const {
  WriteToken(os, binary, "GCL");
  WriteBasicType(os, binary, count_);
  WriteBasicType(os, binary, var_floor_);
  MatrixD m(2, Dim());
  m.row(0) = x_.transpose();
  m.row(1) = x2_.transpose();
  WriteKaldiMatrix(os, binary, m);
}

void GaussStats::Read(std::istream &is, bool binary) {
  ExpectToken(is, binary, "GCL");
  ReadBasicType(is, binary, &count_);
  ReadBasicType(is, binary, &var_floor_);
  MatrixD m;
  ReadKaldiMatrix(is, binary, &m);
  if (m.rows() != 2)
    LK_ERR << "Gaussian statistics: expected a 2-row matrix (sum, sum of "
              "squares), got " << m.rows() << " rows";
  if (!std::isfinite(count_) || count_ < 0.0 || !m.allFinite())
    LK_ERR << "Gaussian statistics: count " << count_
           << " or sums are negative or not finite";
  x_ = m.row(0).transpose();
  x2_ = m.row(1).transpose();
}

GaussStats &TreeStatsAccumulator::StatsFor(const EventType &event, int32 dim,
                                           float var_floor) {
  auto it = map_.find(event);
  if (it != map_.end()) return it->second;
  if (dim_ >= 0 && dim != dim_)
    LK_ERR << "Tree statistics of dimension " << dim << ", expected " << dim_;
  dim_ = dim;
  return map_.emplace(event, GaussStats(dim, var_floor)).first->second;
}

void TreeStatsAccumulator::Add(const BuildTreeStats &stats,
                               const std::string &what) {
  for (const auto &p : stats) {
    if (dim_ >= 0 && p.second.Dim() != dim_)
      LK_ERR << "Tree statistics in " << what << " have dimension "
             << p.second.Dim() << ", expected " << dim_
             << " (from the earlier inputs)";
    dim_ = p.second.Dim();
    auto it = map_.find(p.first);
    if (it == map_.end())
      map_.emplace(p.first, p.second);
    else
      it->second.Add(p.second);
  }
}

void TreeStatsAccumulator::Get(BuildTreeStats *stats) const {
  stats->assign(map_.begin(), map_.end());
}

void WriteBuildTreeStats(std::ostream &os, bool binary,
                         const BuildTreeStats &stats) {
  WriteToken(os, binary, "BTS");
  WriteBasicType(os, binary, static_cast<uint32>(stats.size()));
  for (const auto &p : stats) {
    WriteToken(os, binary, "EV");
    WriteBasicType(os, binary, static_cast<uint32>(p.first.size()));
    for (const auto &kv : p.first) {
      WriteBasicType(os, binary, kv.first);
      WriteBasicType(os, binary, kv.second);
    }
    if (!binary) os << '\n';
    p.second.Write(os, binary);
  }
  if (!binary) os << '\n';
}

void ReadBuildTreeStats(std::istream &is, bool binary, BuildTreeStats *stats) {
  stats->clear();
  ExpectToken(is, binary, "BTS");
  uint32 size;
  ReadBasicType(is, binary, &size);
  int32 dim = -1;
  for (uint32 i = 0; i < size; ++i) {
    try {
      ExpectToken(is, binary, "EV");
      uint32 n;
      ReadBasicType(is, binary, &n);
      if (n > 1000)
        LK_ERR << "implausible event size " << n;
      EventType event(n);
      for (uint32 j = 0; j < n; ++j) {
        ReadBasicType(is, binary, &event[j].first);
        ReadBasicType(is, binary, &event[j].second);
        if (j > 0 && event[j].first <= event[j - 1].first)
          LK_ERR << "keys of the event are not sorted and unique: "
                 << EventToString(event);
      }
      GaussStats gs;
      gs.Read(is, binary);
      if (dim >= 0 && gs.Dim() != dim)
        LK_ERR << "statistics of dimension " << gs.Dim() << ", expected "
               << dim << " (as the first event)";
      dim = gs.Dim();
      if (!stats->empty() && !(stats->back().first < event))
        LK_ERR << "events are not sorted and unique: "
               << EventToString(event);
      stats->emplace_back(std::move(event), std::move(gs));
    } catch (const Error &e) {
      LK_ERR << "event " << i << " of " << size << ": " << e.message();
    }
  }
}

void ReadTreeStatsFile(const std::string &rxfilename, BuildTreeStats *stats) {
  bool binary;
  Input in;
  if (!in.Open(rxfilename, &binary))
    LK_ERR << "Cannot open tree statistics " << PrintableRxfilename(rxfilename);
  try {
    ReadBuildTreeStats(in.Stream(), binary, stats);
  } catch (const Error &e) {
    LK_ERR << "Reading tree statistics from " << PrintableRxfilename(rxfilename)
           << ": " << e.message();
  }
}

void WriteTreeStatsFile(const std::string &wxfilename, bool binary,
                        const BuildTreeStats &stats) {
  WriteKaldiObjectAtomic(wxfilename, binary, [&](std::ostream &os) {
    WriteBuildTreeStats(os, binary, stats);
  });
}

bool EventValue(const EventType &event, int32 key, int32 *value) {
  for (const auto &kv : event)
    if (kv.first == key) {
      *value = kv.second;
      return true;
    }
  return false;
}

std::string EventToString(const EventType &event) {
  std::ostringstream os;
  for (size_t i = 0; i < event.size(); ++i)
    os << (i ? " " : "") << '(' << event[i].first << ',' << event[i].second
       << ')';
  return os.str();
}

GaussStats SumStats(const BuildTreeStats &stats) {
  GaussStats sum;
  for (const auto &p : stats) sum.Add(p.second);
  return sum;
}

}  // namespace lipkit
