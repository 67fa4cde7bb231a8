// online/online-nnet.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "online/online-nnet.h"

#include <algorithm>

#include "base/log.h"

namespace lipkit {

OnlineNnetForward::OnlineNnetForward(const Nnet<BaseFloat> *nnet,
                                     const Int8Nnet *int8)
    : nnet_(nnet), int8_(int8) {
  LK_ASSERT(nnet != nullptr);
  if (nnet->NumComponents() == 0) LK_ERR << "The network has no components";
  int32 begin = 0;
  for (int32 c = 0; c < nnet->NumComponents(); ++c) {
    const Component<BaseFloat> &comp = nnet->GetComponent(c);
    if (comp.IsFrameLocal()) continue;
    const auto *splice = dynamic_cast<const SpliceComponent<BaseFloat> *>(&comp);
    if (splice == nullptr)
      LK_ERR << "Component " << c << " (" << comp.Type()
             << ") needs whole utterances and has no streaming form";
    seg_begin_.push_back(begin);
    seg_end_.push_back(c);
    SpliceState s;
    s.offsets = splice->offsets();
    s.min_offset = *std::min_element(s.offsets.begin(), s.offsets.end());
    s.max_offset = *std::max_element(s.offsets.begin(), s.offsets.end());
    right_context_ += std::max(0, s.max_offset);
    splices_.push_back(std::move(s));
    begin = c + 1;
  }
  seg_begin_.push_back(begin);
  seg_end_.push_back(nnet->NumComponents());
}

void OnlineNnetForward::Reset() {
  for (SpliceState &s : splices_) {
    s.rows.clear();
    s.first = s.num_in = s.num_out = 0;
  }
  num_in_ = 0;
}

void OnlineNnetForward::Accept(const MatrixF &in, MatrixF *out) {
  if (in.rows() == 0) return;
  if (in.cols() != InputDim())
    LK_ERR << "Input rows have dim " << in.cols() << ", the network expects "
           << InputDim();
  num_in_ += in.rows();
  RunFrom(0, in, false, out);
}

void OnlineNnetForward::InputFinished(MatrixF *out) {
  MatrixF none(0, InputDim());
  RunFrom(0, none, true, out);
}

void OnlineNnetForward::RunFrom(int32 k, const MatrixF &in, bool finished,
                                MatrixF *out) {
  MatrixF seg_out;
  const MatrixF *cur = &in;
  if (in.rows() > 0 && seg_end_[k] > seg_begin_[k]) {
    if (int8_ != nullptr)
      int8_->Feedforward(in, &seg_out, seg_begin_[k], seg_end_[k]);
    else
      nnet_->Feedforward(in, &seg_out, seg_begin_[k], seg_end_[k]);
    cur = &seg_out;
  }
  if (k == static_cast<int32>(splices_.size())) {
    if (cur->rows() == 0) return;
    const int64 old = out->rows();
    if (old == 0) {
      *out = *cur;
    } else {
      out->conservativeResize(old + cur->rows(), cur->cols());
      out->bottomRows(cur->rows()) = *cur;
    }
    return;
  }
  SpliceState &s = splices_[k];
  for (int64 r = 0; r < cur->rows(); ++r) {
    s.rows.push_back(cur->row(r).transpose());
    ++s.num_in;
  }
  MatrixF spliced;
  EmitSplice(&s, finished, &spliced);
  if (spliced.rows() > 0 || finished) RunFrom(k + 1, spliced, finished, out);
}

void OnlineNnetForward::EmitSplice(SpliceState *s, bool finished,
                                   MatrixF *rows) {
  int64 end = finished ? s->num_in : s->num_in - std::max(0, s->max_offset);
  end = std::max(end, s->num_out);
  if (s->num_in == 0) end = s->num_out;
  const int64 n = end - s->num_out;
  const int32 dim = s->rows.empty() ? 0 : static_cast<int32>(s->rows.front().size());
  rows->resize(n, dim * static_cast<int64>(s->offsets.size()));
  for (int64 i = 0; i < n; ++i) {
    const int64 t = s->num_out + i;
    for (size_t j = 0; j < s->offsets.size(); ++j) {
      int64 src = std::min(std::max<int64>(t + s->offsets[j], 0), s->num_in - 1);
      rows->row(i).segment(j * dim, dim) = s->rows[src - s->first].transpose();
    }
  }
  s->num_out = end;
  // Keep the rows later windows still read (row 0 while they reach before
  // the start; at least the last row, for the end's repetition).
  const int64 keep_from =
      std::min(std::max<int64>(0, s->num_out + s->min_offset), s->num_in - 1);
  while (s->first < keep_from) {
    s->rows.pop_front();
    ++s->first;
  }
}

}  // namespace lipkit
