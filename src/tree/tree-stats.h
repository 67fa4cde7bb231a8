// tree/tree-stats.h -- the statistics of decision-tree building: for each
// event (phone context window and pdf class) the Gaussian sufficient
// statistics of its frames, and their file format.
//
// The file format is Kaldi's (acc-tree-stats output, binary or text):
//   BTS <num-events> { EV <size> <key> <value> ... GCL <count> <var-floor>
//   <2 x dim double matrix: sum; sum of squares> }*
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_TREE_TREE_STATS_H_
#define LIPKIT_TREE_TREE_STATS_H_

#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "matrix/matrix-common.h"
#include "tree/context-dep.h"

namespace lipkit {

/// Count, sum and sum of squares of frames (double), with the variance
/// floor used when the likelihood of the data under one diagonal Gaussian
/// is computed (Kaldi's GaussClusterable).
class GaussStats {
 public:
  GaussStats() {}
  GaussStats(int32 dim, float var_floor)
      : var_floor_(var_floor), x_(VectorD::Zero(dim)), x2_(VectorD::Zero(dim)) {}
  int32 Dim() const { return static_cast<int32>(x_.size()); }
  double Count() const { return count_; }
  float VarFloor() const { return var_floor_; }
  const VectorD &Sum() const { return x_; }
  const VectorD &SumSq() const { return x2_; }
  /// Adds one frame of `dim` floats with weight `weight`.
  void AddFrame(const float *frame, double weight);
  void Add(const GaussStats &other);
  void Sub(const GaussStats &other);
  /// Log-likelihood of the frames under their ML diagonal Gaussian with
  /// variances floored at VarFloor(): -0.5 n (d (1 + log 2 pi) + sum log var).
  /// 0 for a count <= 0.
  double Objf() const;
  /// Mean and floored variance (count must be > 0).
  void MeanVar(VectorD *mean, VectorD *var) const;
  void Write(std::ostream &os, bool binary) const;
  void Read(std::istream &is, bool binary);

 private:
  double count_ = 0.0;
  float var_floor_ = 0.01f;
  VectorD x_, x2_;
};

/// Events with their statistics, sorted by event, each event once.
typedef std::vector<std::pair<EventType, GaussStats>> BuildTreeStats;

/// Accumulates statistics by event.
class TreeStatsAccumulator {
 public:
  /// Stats of `event` (created with `dim` and `var_floor` if new).
  GaussStats &StatsFor(const EventType &event, int32 dim, float var_floor);
  /// Adds all of `stats` (dimensions must agree; throws naming `what`).
  void Add(const BuildTreeStats &stats, const std::string &what);
  int32 NumEvents() const { return static_cast<int32>(map_.size()); }
  void Get(BuildTreeStats *stats) const;

 private:
  std::map<EventType, GaussStats> map_;
  int32 dim_ = -1;
};

void WriteBuildTreeStats(std::ostream &os, bool binary,
                         const BuildTreeStats &stats);
/// Reads the format above; throws on bad or truncated input, or when the
/// events' dimensions differ.
void ReadBuildTreeStats(std::istream &is, bool binary, BuildTreeStats *stats);
/// Reads a stats file; errors name the file and the event index.
void ReadTreeStatsFile(const std::string &rxfilename, BuildTreeStats *stats);
/// Writes a stats file atomically (binary or text).
void WriteTreeStatsFile(const std::string &wxfilename, bool binary,
                        const BuildTreeStats &stats);

/// Value of `key` in `event`; false if absent.
bool EventValue(const EventType &event, int32 key, int32 *value);
/// "(key,value) (key,value) ..." for messages.
std::string EventToString(const EventType &event);

/// Sum of all statistics (dimension of the first; empty stats give dim 0).
GaussStats SumStats(const BuildTreeStats &stats);

}  // namespace lipkit

#endif  // LIPKIT_TREE_TREE_STATS_H_
