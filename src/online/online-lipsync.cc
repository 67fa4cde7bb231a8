// online/online-lipsync.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "online/online-lipsync.h"

#include <algorithm>

#include "base/log.h"
#include "util/file-utils.h"
#include "util/parse-options.h"

namespace lipkit {

void OnlineLipSyncOptions::Register(OptionsItf *opts) {
  opts->Register("postprocess", &postprocess,
                 "Post-process the network's output (median, bias, scales, "
                 "clamping: bsc-postprocess); false: the raw output");
  opts->Register("postprocess-config", &postprocess_config,
                 "bsc-postprocess options (default: <regressor-dir>/"
                 "postprocess.conf if there is one, else bsc-postprocess's "
                 "defaults)");
  opts->Register("causal-bias", &causal_bias,
                 "Bias windows that end at the frame (bsc-postprocess "
                 "--bias-centered=false), so the bias adds no delay");
  opts->Register("int8", &int8,
                 "Run the network in int8 (weights per output channel, "
                 "activations per frame; AVX-512 VNNI where the CPU has it): "
                 "faster, BSCs within about 0.005 of the float network's");
  opts->Register("frames-per-chunk", &frames_per_chunk,
                 "Feature frames given to the network at a time: more run "
                 "faster (one product over several frames) and add "
                 "frames-per-chunk - 1 frames of look-ahead");
}

LipSyncModel::LipSyncModel(const std::string &dir,
                           const OnlineLipSyncOptions &opts)
    : postprocess_(opts.postprocess), frames_per_chunk_(opts.frames_per_chunk) {
  if (frames_per_chunk_ < 1 || frames_per_chunk_ > 1000)
    LK_ERR << "--frames-per-chunk must be in [1, 1000], got " << frames_per_chunk_;
  const std::string nnet_file = dir + "/final.nnet",
                    fbank_file = dir + "/fbank.conf",
                    names_file = dir + "/target_names.txt";
  for (const std::string &f : {nnet_file, fbank_file, names_file})
    if (!FileExists(f))
      LK_ERR << "Regressor directory " << dir << ": " << f
             << " is missing (nnet-regress's output: final.nnet, fbank.conf, "
                "target_names.txt)";
  nnet_.Read(nnet_file);
  if (opts.int8) int8_.reset(new Int8Nnet(&nnet_));
  {
    ParseOptions po("");
    fbank_opts_.Register(&po);
    po.ReadConfigFile(fbank_file);
    fbank_opts_.Validate();
  }
  names_ = BscNames::Read(names_file);
  if (names_.Dim() != nnet_.OutputDim())
    LK_ERR << names_file << " has " << names_.Dim() << " names but "
           << nnet_file << " outputs " << nnet_.OutputDim() << " values";
  const int32 feat_dim =
      fbank_opts_.mel_opts.num_bins + (fbank_opts_.use_energy ? 1 : 0);
  if (feat_dim != nnet_.InputDim())
    LK_ERR << fbank_file << " gives " << feat_dim << " features but "
           << nnet_file << " expects " << nnet_.InputDim();
  pp_source_ = opts.postprocess_config;
  if (pp_source_.empty() && FileExists(dir + "/postprocess.conf"))
    pp_source_ = dir + "/postprocess.conf";
  if (!pp_source_.empty()) {
    ParseOptions po("");
    pp_opts_.Register(&po);
    po.ReadConfigFile(pp_source_);
  }
  if (opts.causal_bias) pp_opts_.bias_centered = false;
  pp_opts_.Validate();
  if (postprocess_ && pp_opts_.bias_window > 0 && pp_opts_.bias_average_window == 0)
    LK_ERR << (pp_source_.empty() ? "the defaults" : pp_source_)
           << ": --bias-average-window=0 (the utterance mean) needs the whole "
              "utterance; live lip sync needs a window (e.g. 60)";
  scales_ = ComputeBscScales(pp_opts_, names_);
}

double LipSyncModel::FrameRate() const {
  const FrameExtractionOptions &f = fbank_opts_.frame_opts;
  if (f.frame_rate > 0) return f.frame_rate;
  return f.samp_freq / f.WindowShift();
}

OnlineLipSync::OnlineLipSync(const LipSyncModel *model)
    : model_(model),
      fbank_(model->GetFbankOptions()),
      nnet_(&model->GetNnet(), model->GetInt8Nnet()) {
  if (model->Postprocess())
    pp_.reset(new OnlineBscPostprocessor(model->GetPostprocessOptions(),
                                         model->Scales()));
}

int32 OnlineLipSync::DelayFrames() const {
  return nnet_.RightContext() + (pp_ ? pp_->Delay() : 0) +
         model_->FramesPerChunk() - 1;
}

double OnlineLipSync::LookAheadMs() const {
  return 1000.0 * DelayFrames() / FrameRate() +
         model_->GetFbankOptions().frame_opts.frame_length_ms;
}

void OnlineLipSync::Reset() {
  fbank_.Reset();
  nnet_.Reset();
  if (pp_) pp_->Reset();
  num_feats_used_ = 0;
  finished_ = false;
  frames_.clear();
  frames_offset_ = num_ready_ = 0;
}

void OnlineLipSync::AcceptWaveform(float sampling_rate, const float *samples,
                                   int64 n) {
  if (finished_) LK_ERR << "AcceptWaveform() after InputFinished() (Reset() first)";
  fbank_.AcceptWaveform(sampling_rate, samples, n);
  Pump(false);
}

void OnlineLipSync::InputFinished() {
  if (finished_) return;
  fbank_.InputFinished();
  Pump(true);
  net_out_.resize(0, nnet_.OutputDim());
  nnet_.InputFinished(&net_out_);
  if (pp_) {
    Store(net_out_);
    pp_->InputFinished();
    Store(MatrixF());
  } else {
    Store(net_out_);
  }
  finished_ = true;
}

void OnlineLipSync::Pump(bool at_end) {
  const int64 n = fbank_.NumFramesReady();
  if (n == num_feats_used_) return;
  if (!at_end && n - num_feats_used_ < model_->FramesPerChunk()) return;
  fbank_.GetFrames(num_feats_used_, n, &feats_);
  num_feats_used_ = n;
  // Filterbank frames are not needed again once the network has them.
  fbank_.DiscardFramesBefore(n);
  net_out_.resize(0, nnet_.OutputDim());
  nnet_.Accept(feats_, &net_out_);
  Store(net_out_);
}

void OnlineLipSync::Store(const MatrixF &rows) {
  const int32 dim = Dim();
  auto append = [&](const float *row) {
    frames_.insert(frames_.end(), row, row + dim);
    ++num_ready_;
  };
  if (!pp_) {
    for (int64 r = 0; r < rows.rows(); ++r) append(rows.row(r).data());
    return;
  }
  VectorF frame;
  for (int64 r = 0; r < rows.rows(); ++r) {
    pp_->AcceptFrame(rows.row(r).transpose());
    while (pp_->GetFrame(&frame)) append(frame.data());
  }
  while (pp_->GetFrame(&frame)) append(frame.data());
}

void OnlineLipSync::GetFrame(int64 t, VectorF *frame) const {
  if (t < frames_offset_ || t >= num_ready_)
    LK_ERR << "Frame " << t << " is not available (frames " << frames_offset_
           << " to " << num_ready_ - 1 << " are)";
  const int32 dim = Dim();
  frame->resize(dim);
  std::copy(frames_.begin() + (t - frames_offset_) * dim,
            frames_.begin() + (t - frames_offset_ + 1) * dim, frame->data());
}

void OnlineLipSync::DiscardFramesBefore(int64 t) {
  t = std::min(t, num_ready_);
  if (t <= frames_offset_) return;
  frames_.erase(frames_.begin(), frames_.begin() + (t - frames_offset_) * Dim());
  frames_offset_ = t;
}

}  // namespace lipkit
