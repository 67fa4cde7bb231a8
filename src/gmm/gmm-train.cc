// gmm/gmm-train.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).

// GCC 12 with AVX-512 reports false (maybe-)uninitialized warnings inside
// Eigen's vectorised reductions.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"

#include "gmm/gmm-train.h"

#include "base/timer.h"

#include <Eigen/Dense>
#include <algorithm>
#include <set>
#include <sstream>

#include "base/log.h"
#include "util/kaldi-io.h"
#include "util/text-utils.h"

namespace lipkit {

void FeatureMoments::Accumulate(const MatrixF &feats) {
  if (count_ == 0 && sum_.size() == 0) {
    sum_.setZero(feats.cols());
    sumsq_.setZero(feats.cols());
  }
  if (feats.cols() != sum_.size())
    LK_ERR << "FeatureMoments: dimension " << feats.cols() << ", expected "
           << sum_.size();
  MatrixD x = feats.cast<double>();
  sum_ += x.colwise().sum().transpose();
  sumsq_ += x.array().square().matrix().colwise().sum().transpose();
  count_ += feats.rows();
}

void FeatureMoments::Get(VectorD *mean, VectorD *var) const {
  if (count_ == 0) LK_ERR << "FeatureMoments: no frames accumulated";
  *mean = sum_ / static_cast<double>(count_);
  *var = sumsq_ / static_cast<double>(count_) - mean->cwiseProduct(*mean);
}

void InitMonophoneModel(const HmmTopology &topo,
                        const std::vector<std::vector<int32>> &shared_phones,
                        const VectorD &mean, const VectorD &var,
                        ContextDependency *tree, TransitionModel *trans_model,
                        AmDiagGmm *am) {
  std::set<int32> in_sets;
  std::vector<std::vector<int32>> sets;
  for (const auto &s : shared_phones) {
    for (int32 p : s) {
      if (!topo.IsPhone(p))
        LK_ERR << "Shared phones: phone " << p << " is not in the topology";
      if (!in_sets.insert(p).second)
        LK_ERR << "Shared phones: phone " << p << " is in more than one set";
    }
    if (!s.empty()) sets.push_back(s);
  }
  for (int32 p : topo.GetPhones())
    if (!in_sets.count(p)) sets.push_back({p});
  // Kaldi numbers pdfs in the order of the phone sets sorted by their
  // first phone.
  std::sort(sets.begin(), sets.end(),
            [](const std::vector<int32> &a, const std::vector<int32> &b) {
              return *std::min_element(a.begin(), a.end()) <
                     *std::min_element(b.begin(), b.end());
            });
  std::vector<int32> num_classes(topo.GetPhones().back() + 1, 0);
  for (int32 p : topo.GetPhones()) num_classes[p] = topo.NumPdfClasses(p);
  *tree = MonophoneContextDependency(sets, num_classes);
  *trans_model = TransitionModel(*tree, topo);
  VectorD v = var;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!(v[i] > 0.0))
      LK_ERR << "InitMonophoneModel: variance of dimension " << i << " is "
             << v[i] << " (constant features?)";
  am->Init(trans_model->NumPdfs(), mean, v);
}

void ReadPhoneSets(const std::string &rxfilename,
                   std::vector<std::vector<int32>> *sets) {
  Input in(rxfilename);
  std::string line;
  int32 line_no = 0;
  sets->clear();
  while (std::getline(in.Stream(), line)) {
    ++line_no;
    std::vector<std::string> f;
    SplitStringToVector(line, " \t\r", true, &f);
    if (f.empty()) continue;
    std::vector<int32> s(f.size());
    for (size_t i = 0; i < f.size(); ++i)
      if (!ConvertStringToInteger(f[i], &s[i]) || s[i] <= 0)
        LK_ERR << "Phone sets " << PrintableRxfilename(rxfilename) << " line "
               << line_no << ": expected phone ids, got '" << line << "'";
    sets->push_back(s);
  }
}

AlignStatus AlignUtterance(const TransitionModel &trans_model,
                           const ContextDependency &tree,
                           const AmDiagGmm &am, const Lexicon &lexicon,
                           const TrainingGraphOptions &graph_opts,
                           const AlignConfig &align_config,
                           float acoustic_scale, const MatrixF &feats,
                           const std::vector<int32> &words,
                           std::vector<int32> *alignment, double *score,
                           bool *retried, std::string *message,
                           double *graph_seconds) {
  *retried = false;
  AlignGraph graph;
  Timer timer;
  bool built = BuildTrainingGraph(trans_model, &tree, lexicon, words,
                                  graph_opts, &graph, message);
  if (graph_seconds) *graph_seconds += timer.Elapsed();
  if (!built) return AlignStatus::kUnknownWord;
  return AlignCompiledUtterance(graph, am, align_config, acoustic_scale, feats,
                                alignment, score, retried, message);
}

AlignStatus AlignCompiledUtterance(const AlignGraph &graph, const AmDiagGmm &am,
                                   const AlignConfig &align_config,
                                   float acoustic_scale, const MatrixF &feats,
                                   std::vector<int32> *alignment, double *score,
                                   bool *retried, std::string *message) {
  *retried = false;
  int32 min_frames = graph.MinFrames();
  if (feats.rows() < min_frames || min_frames == 0) {
    *message = "too short for its transcript: " + std::to_string(feats.rows()) +
               " frames, at least " + std::to_string(min_frames) + " needed";
    return AlignStatus::kTooShort;
  }
  MatrixF loglikes;
  am.LogLikelihoods(feats, graph.pdfs, &loglikes);
  if (!AlignWithRetry(graph, loglikes, acoustic_scale, align_config, alignment,
                      score, retried)) {
    *message = "no path within the beam";
    return AlignStatus::kNoPath;
  }
  return AlignStatus::kOk;
}

bool AlignTally::Record(const std::string &key, AlignStatus status,
                        bool retried, float retry_beam,
                        const std::string &message, double score,
                        int64 num_frames) {
  if (retried) {
    ++num_retried_;
    LK_WARN << "Retried utterance " << key << " with beam " << retry_beam;
  }
  if (status != AlignStatus::kOk) {
    LK_WARN << "Skipping utterance " << key << ": " << message;
    ++num_err_;
    return false;
  }
  tot_like_ += score;
  frames_ += num_frames;
  ++num_done_;
  return true;
}

std::string AlignTally::Summary(double seconds,
                                const std::string &extra) const {
  std::ostringstream os;
  os << "Done " << num_done_ << ", errors on " << num_err_ << ", retried "
     << num_retried_ << "; average score per frame "
     << (frames_ ? tot_like_ / frames_ : 0.0) << " over " << frames_
     << " frames (" << (seconds > 0 ? frames_ / seconds : 0.0)
     << " frames per second" << extra << ").";
  return os.str();
}

}  // namespace lipkit
