// seq/smbr-train.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
// GCC 12 false positive inside its AVX-512 intrinsics (see nnet-component.cc).
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include "seq/smbr-train.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "base/log.h"
#include "base/timer.h"
#include "nnet/nnet-loss.h"
#include "seq/smbr.h"
#include "util/file-utils.h"
#include "util/kaldi-io.h"
#include "util/kaldi-table.h"
#include "util/table-types.h"

namespace lipkit {

void SmbrTrainOptions::Register(OptionsItf *opts) {
  opts->Register("acoustic-scale", &acoustic_scale,
                 "Scale on the pseudo log-likelihoods in the sequence posteriors");
  SgdTrainOptions::Register(opts,
                            "Learning rate (one step per utterance, gradient "
                            "summed over its frames)",
                            true);
  opts->Register("xent-regularize", &xent_regularize,
                 "Weight of the frame cross-entropy added to the sMBR loss");
  opts->Register("silence-phones", &silence_phones,
                 "Colon-separated phone ids whose frames are left out of the "
                 "accuracy, e.g. 1:2");
  opts->Register("prior-scale", &prior_scale, "Scale of the log-prior");
  opts->Register("prior-floor", &prior_floor,
                 "Pdfs with a prior below this get a log-likelihood of -1e10");
  opts->Register("num-iters", &num_iters, "Number of epochs");
}

void SmbrTrainOptions::Validate() const {
  SgdTrainOptions::Validate();
  if (!(acoustic_scale > 0))
    LK_ERR << "--acoustic-scale must be > 0, got " << acoustic_scale;
  if (!(xent_regularize >= 0)) LK_ERR << "--xent-regularize must be >= 0";
  if (!(prior_scale >= 0)) LK_ERR << "--prior-scale must be >= 0";
  if (num_iters < 1) LK_ERR << "--num-iters must be >= 1";
}

std::string SmbrTrainOptions::ToString() const {
  std::ostringstream os;
  os << "--acoustic-scale=" << acoustic_scale << " "
     << SgdTrainOptions::ToString() << " --xent-regularize=" << xent_regularize
     << " --silence-phones=" << silence_phones << " --prior-scale="
     << prior_scale << " --num-iters=" << num_iters;
  return os.str();
}

void EstimatePhoneLmFromTable(const std::string &phones_rspecifier,
                              const std::vector<int32> &phone_map,
                              const PhoneLmOptions &opts, PhoneLm *lm) {
  std::vector<std::vector<int32>> seqs;
  int64 num_phones = 0;
  for (SequentialInt32VectorReader reader(phones_rspecifier); !reader.Done();
       reader.Next()) {
    seqs.push_back(reader.Value());
    for (int32 &p : seqs.back()) {
      if (p <= 0 || (!phone_map.empty() &&
                     (p >= static_cast<int32>(phone_map.size()) ||
                      phone_map[p] == 0)))
        LK_ERR << "Phone sequences " << phones_rspecifier << ", key "
               << reader.Key() << ": phone id " << p
               << " is not a phone of the transition model";
      if (!phone_map.empty()) p = phone_map[p];
    }
    num_phones += seqs.back().size();
  }
  if (seqs.empty())
    LK_ERR << "No phone sequences in " << phones_rspecifier;
  lm->Estimate(seqs, opts);
  LK_LOG << "Phone " << opts.order << "-gram from " << seqs.size()
         << " sequences (" << num_phones << " phones, "
         << lm->Phones().size() << " distinct): " << lm->NumStates()
         << " states, training perplexity " << lm->Perplexity(seqs);
}

void CountPdfs(const std::string &ali_rspecifier, int32 num_pdfs,
               VectorD *counts) {
  counts->setZero(num_pdfs);
  for (SequentialInt32VectorReader reader(ali_rspecifier); !reader.Done();
       reader.Next())
    for (int32 p : reader.Value()) {
      if (p < 0 || p >= num_pdfs)
        LK_ERR << "Pdf alignments " << ali_rspecifier << ", key "
               << reader.Key() << ": pdf " << p << " outside [0, " << num_pdfs
               << ")";
      (*counts)(p) += 1.0;
    }
}

void InitSmbrSetup(const TransitionModel &trans_model, const PhoneLm &lm,
                   const DenGraphOptions &graph_opts, const VectorD &counts,
                   const SmbrTrainOptions &opts, SmbrSetup *setup) {
  opts.Validate();
  BuildDenGraph(trans_model, lm, graph_opts, &setup->graph);
  LK_LOG << "Denominator graph: " << setup->graph.NumNodes() << " states, "
         << setup->graph.NumArcs() << " arcs over "
         << setup->graph.num_pdfs << " pdfs";
  std::set<int32> sil;
  if (!opts.silence_phones.empty()) {
    std::istringstream is(opts.silence_phones);
    std::string tok;
    while (std::getline(is, tok, ':')) {
      char *end = nullptr;
      const long p = std::strtol(tok.c_str(), &end, 10);
      if (tok.empty() || *end != '\0' || !trans_model.GetTopo().IsPhone(p))
        LK_ERR << "--silence-phones=" << opts.silence_phones << ": '" << tok
               << "' is not a phone of the transition model";
      sil.insert(p);
    }
  }
  setup->silence_pdf.assign(trans_model.NumPdfs(), false);
  for (int32 ts = 1; ts <= trans_model.NumTransitionStates(); ts++) {
    const TransitionModel::Tuple &tup = trans_model.TransitionStateToTuple(ts);
    if (sil.count(tup.phone)) setup->silence_pdf[tup.pdf] = true;
  }
  if (counts.size() != trans_model.NumPdfs())
    LK_ERR << "Pdf counts have dim " << counts.size()
           << ", the transition model has " << trans_model.NumPdfs() << " pdfs";
  setup->prior.reset(new PdfPrior(counts, opts.prior_scale, opts.prior_floor));
}

bool ComputeSmbrFromOutput(const DenGraph &graph, const PdfPrior &prior,
                           const MatrixF &output, bool log_output,
                           const std::vector<int32> &ref,
                           double acoustic_scale, SmbrResult *result,
                           MatrixF *diff) {
  MatrixF loglike;
  if (log_output) loglike = output;
  else loglike = output.array().max(1e-20f).log().matrix();
  prior.SubtractOnLogPost(&loglike);
  MatrixF grad;
  if (!ComputeSmbr(graph, loglike, ref, acoustic_scale, result,
                   diff ? &grad : nullptr))
    return false;
  if (diff) {
    // Through log-softmax: d loglike_k / d z_j = delta_kj - y_j, so
    // dF/dz = g - y sum_k g_k; the loss is -F.
    MatrixF y;
    if (log_output) y = output.array().exp().matrix();
    else y = output;
    const VectorF gsum = grad.rowwise().sum();
    *diff = y.array().colwise() * gsum.array();
    *diff -= grad;
  }
  return true;
}

SmbrEpochResult RunSmbrEpoch(FrameSource *source, bool train,
                             const SmbrTrainOptions &opts,
                             const SmbrSetup &setup, double learn_rate,
                             int64 expected_frames, Nnet<BaseFloat> *nnet) {
  Timer timer;
  const int32 n = nnet->NumComponents();
  if (n == 0) LK_ERR << "The network is empty";
  const std::string last = nnet->GetComponent(n - 1).Type();
  const bool log_output = (last == "<LogSoftmax>");
  if (!log_output && last != "<Softmax>")
    LK_ERR << "Sequence training needs a network ending in <Softmax> or "
           << "<LogSoftmax>, this one ends in " << last;
  const int32 num_pdfs = setup.graph.num_pdfs;
  if (nnet->OutputDim() != num_pdfs)
    LK_ERR << "The network has " << nnet->OutputDim()
           << " outputs but the transition model has " << num_pdfs << " pdfs";
  const int32 begin = nnet->FrameLocalBegin();
  if (train && begin >= n)
    LK_ERR << "The network has no frame-local components to train";
  SgdOptions sgd;
  sgd.learn_rate = learn_rate;
  sgd.momentum = opts.momentum;
  sgd.l2_penalty = opts.l2_penalty;
  if (train) nnet->ResetMomentum();
  ProgressLogger progress(train ? "training frames" : "held-out frames",
                          expected_frames);
  SmbrEpochResult res;
  MatrixF feats, x, out, diff, xent_diff;
  FrameTargets ft;
  Posterior targets;
  std::vector<int32> ref;
  std::string key;
  while (source->Next(&key, &feats, &targets)) {
    int32 frames = 0;
    if (!CheckTrainingUtterance(key, feats, targets, nnet->InputDim(),
                                num_pdfs, opts.length_tolerance, &frames)) {
      res.num_failed++;
      continue;
    }
    // The reference pdf of a frame is its heaviest target.
    ft.ids.resize(frames, 1);
    ft.weights.setOnes(frames, 1);
    ref.assign(frames, -1);
    for (int32 t = 0; t < frames; t++) {
      int32 best = -1;
      float best_w = -1.0f;
      for (const auto &p : targets[t])
        if (p.second > best_w) {
          best_w = p.second;
          best = p.first;
        }
      ft.ids(t, 0) = best;
      ref[t] = best >= 0 && setup.silence_pdf[best] ? -1 : best;
    }
    nnet->Feedforward(feats, &x, 0, begin);
    if (x.rows() > frames) x.conservativeResize(frames, Eigen::NoChange);
    const MatrixF *output;
    if (train) {
      output = &nnet->Propagate(x, begin);
    } else {
      nnet->Feedforward(x, &out, begin);
      output = &out;
    }
    SmbrResult r;
    Timer graph_timer;
    const bool ok =
        ComputeSmbrFromOutput(setup.graph, *setup.prior, *output, log_output,
                              ref, opts.acoustic_scale, &r,
                              train ? &diff : nullptr);
    res.graph_seconds += graph_timer.Elapsed();
    if (!ok) {
      LK_WARN << "Utterance " << key << ": no path of " << frames
              << " frames through the denominator graph (or non-finite "
              << "network output)";
      res.num_failed++;
      continue;
    }
    XentStats xs;
    ComputeXent(*output, log_output, ft, &xs,
                train && opts.xent_regularize > 0 ? &xent_diff : nullptr);
    res.xent.Add(xs);
    res.objective += r.objective;
    res.num_scored += r.num_scored;
    res.num_done++;
    LK_VLOG(1) << "Utterance " << key << ": " << frames
               << " frames, sMBR objective " << r.objective << " ("
               << r.Accuracy() << " per scored frame), frame accuracy "
               << xs.Accuracy() << ", log-probability " << r.log_prob;
    if (train) {
      if (opts.xent_regularize > 0) diff += opts.xent_regularize * xent_diff;
      nnet->Backprop(diff, n - 1, sgd);
    }
    progress.Update(res.xent.num_frames);
  }
  res.seconds = timer.Elapsed();
  CheckPassFailures(res.num_done, res.num_failed, opts.max_fail_frac);
  return res;
}

namespace {

void LogEpoch(const char *what, int32 iter, const SmbrEpochResult &r) {
  LK_LOG << "Epoch " << iter << " " << what << ": sMBR objective "
         << 100 * r.Accuracy() << "% (" << r.objective << " of "
         << r.num_scored << " scored frames), frame accuracy "
         << 100 * r.xent.Accuracy() << "%, cross-entropy " << r.xent.AvgLoss()
         << ", " << r.xent.num_frames << " frames in " << r.seconds << " s ("
         << static_cast<int64>(r.FramesPerSecond()) << " frames/s, "
         << (r.seconds > 0 ? 100 * r.graph_seconds / r.seconds : 0.0)
         << "% in the graph)";
}

EpochStats SmbrEpochStats(const SmbrEpochResult &r) {
  EpochStats s;
  s.loss = -r.Accuracy();
  s.objective = 100 * r.Accuracy();
  s.accuracy = 100 * r.xent.Accuracy();
  s.frames = r.xent.num_frames;
  s.seconds = r.seconds;
  return s;
}

}  // namespace

EpochStats SmbrEpochObjective::Train(int32 iter, double learn_rate,
                                     int64 expected_frames,
                                     Nnet<BaseFloat> *nnet) {
  std::unique_ptr<FrameSource> src = make_train_();
  const SmbrEpochResult tr = RunSmbrEpoch(src.get(), true, opts_, setup_,
                                          learn_rate, expected_frames, nnet);
  LogEpoch("training", iter, tr);
  return SmbrEpochStats(tr);
}

EpochStats SmbrEpochObjective::HeldOut(int32 iter, Nnet<BaseFloat> *nnet) {
  std::unique_ptr<FrameSource> src = make_heldout_();
  const SmbrEpochResult cv =
      RunSmbrEpoch(src.get(), false, opts_, setup_, 0.0, 0, nnet);
  LogEpoch(iter == 0 ? "(initial model) held-out" : "held-out", iter, cv);
  return SmbrEpochStats(cv);
}

std::string SmbrEpochObjective::DescribeLoss(double loss) const {
  std::ostringstream os;
  os << "sMBR objective " << -100 * loss << "%";
  return os.str();
}

void TrainSmbr(const FrameSourceMaker &make_train,
               const FrameSourceMaker &make_heldout,
               const SmbrTrainOptions &opts, const SmbrSetup &setup,
               const std::string &dir, Nnet<BaseFloat> *nnet) {
  opts.Validate();
  SmbrEpochObjective objective(make_train, make_heldout, opts, setup);
  EpochDriverOptions driver =
      ConstantSchedule(opts.num_iters, opts.learn_rate, setup.train_frames);
  driver.dir = dir;
  RunEpochs(driver, &objective, nnet);
}

}  // namespace lipkit
