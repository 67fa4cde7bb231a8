// online/online-nnet.h -- a network run on chunks of frames as they come.
//
// Every component but <Splice> treats rows on their own, so the network is
// cut at each <Splice> into frame-local segments.  A splice with offsets
// o_min..o_max emits row t once row t + o_max of its input is there (rows
// before the start read row 0, as nnet-forward does on a whole utterance);
// at InputFinished() the last rows are made with the end repeated, also as
// nnet-forward does.  So, once the input is finished, the output equals
// nnet-forward's on the whole utterance, up to the float rounding of
// products over a different number of rows.  The look-ahead is the sum of
// the splices' largest offsets (RightContext()).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_ONLINE_ONLINE_NNET_H_
#define LIPKIT_ONLINE_ONLINE_NNET_H_

#include <deque>
#include <vector>

#include "base/types.h"
#include "matrix/matrix-common.h"
#include "nnet/nnet-int8.h"
#include "nnet/nnet-nnet.h"

namespace lipkit {

class OnlineNnetForward {
 public:
  /// The network is not owned and must outlive this object.  With `int8`
  /// (its int8 form, also not owned) the segments run through it.
  explicit OnlineNnetForward(const Nnet<BaseFloat> *nnet,
                             const Int8Nnet *int8 = nullptr);
  int32 InputDim() const { return nnet_->InputDim(); }
  int32 OutputDim() const { return nnet_->OutputDim(); }
  /// Frames of input needed after a frame before its output can be made.
  int32 RightContext() const { return right_context_; }
  /// Input rows (InputDim() columns); runs the network on every row that
  /// has its right context.  Output rows are appended to *out.
  void Accept(const MatrixF &in, MatrixF *out);
  /// Ends the utterance: the remaining output rows.
  void InputFinished(MatrixF *out);
  int64 NumInputFrames() const { return num_in_; }
  /// Forgets the utterance.
  void Reset();

 private:
  // One <Splice> with the rows its windows still need.
  struct SpliceState {
    std::vector<int32> offsets;
    int32 min_offset = 0, max_offset = 0;
    std::deque<VectorF> rows;  // input rows first .. num_in-1
    int64 first = 0, num_in = 0, num_out = 0;
  };
  // Runs segment k (the frame-local components after splice k-1) on `in`
  // and feeds the result onwards; `finished` flushes the splices after it.
  void RunFrom(int32 k, const MatrixF &in, bool finished, MatrixF *out);
  // The rows splice s can make now.
  void EmitSplice(SpliceState *s, bool finished, MatrixF *rows);

  const Nnet<BaseFloat> *nnet_;
  const Int8Nnet *int8_;
  // Segment k: components [seg_begin_[k], seg_end_[k]); splice k sits at
  // component seg_end_[k] (for k < num splices).
  std::vector<int32> seg_begin_, seg_end_;
  std::vector<SpliceState> splices_;
  int32 right_context_ = 0;
  int64 num_in_ = 0;
  MatrixF scratch_;
};

}  // namespace lipkit

#endif  // LIPKIT_ONLINE_ONLINE_NNET_H_
