// nnet/nnet-int8.h -- int8 inference of a trained network.
//
// The weights of every affine, linear and convolution component become
// int8 with one scale per output (symmetric: max |w| / 127); the input of
// each such layer becomes uint8 with one scale per row (max |x| / 127, an
// offset of 128, computed as the rows come: dynamic quantisation).  The
// products are summed exactly in int32 -- by AVX-512 VNNI (vpdpbusd, 64
// multiply-adds an instruction) where the CPU has it, else by the same
// integer arithmetic in plain C++, so both give identical results -- and
// y = s_x s_w (sum - 128 sum_k w_k) + b is computed in float.  Every other
// component (SELU, splice, normalisation...) runs in float as it is.
//
// This trades exactness for speed: the outputs differ from the float
// network's by the rounding of the 8-bit grid (see nnet-int8-test.cc for
// the bound on the online fixture; tests/bench/online-bench.sh reports the
// BSC difference on a trained regressor).
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#ifndef LIPKIT_NNET_NNET_INT8_H_
#define LIPKIT_NNET_NNET_INT8_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "matrix/matrix-common.h"
#include "nnet/nnet-nnet.h"

namespace lipkit {

/// y = x W^T + b with W (outputs x inputs) held as int8.
class Int8Affine {
 public:
  Int8Affine(const MatrixF &weights, const VectorF &bias);
  int32 InputDim() const { return in_; }
  int32 OutputDim() const { return out_; }
  /// x: rows x InputDim(); y: rows x OutputDim().
  void Forward(const float *x, int64 rows, float *y) const;
  /// Rows already quantised (uint8, offset 128, PaddedInputDim() bytes
  /// each, the padding 128) with their scales.
  void ForwardQuantized(const uint8_t *q, const float *row_scales, int64 rows,
                        float *y) const;
  int32 PaddedInputDim() const { return k4_ * 4; }

 private:
  int32 in_, out_, k4_, nblocks_;  // k4_: inputs / 4 rounded up; blocks of 16 outputs
  std::vector<int8_t> packed_;      // [block][k4][16 outputs][4 inputs]
  std::vector<float> scale_;        // per output
  std::vector<int32_t> offset_;     // 128 * sum_k w_q[o][k], per output
  std::vector<float> bias_;
  // Scratch, grown as needed and never zero-filled (every byte is written).
  mutable std::unique_ptr<uint8_t[]> q_;
  mutable std::unique_ptr<float[]> row_scale_;
  mutable std::unique_ptr<int32_t[]> acc_;
  mutable size_t q_cap_ = 0, scale_cap_ = 0, acc_cap_ = 0;
};

/// Grows *buf to at least n elements (contents not kept, not zeroed).
template <typename T>
T *GrowBuffer(std::unique_ptr<T[]> *buf, size_t *cap, size_t n) {
  if (n > *cap) {
    buf->reset(new T[n]);
    *cap = n;
  }
  return buf->get();
}

/// Quantises one row of n floats to uint8 (offset 128, padded to `padded`
/// bytes with 128); returns its scale.  Throws on a non-finite value.
float QuantizeRow(const float *x, int32 n, int32 padded, uint8_t *q);

/// True if this CPU runs the AVX-512 VNNI kernel (else the portable one).
bool Int8UsesVnni();
/// Tests: force the portable kernel (false: back to the CPU's best).
void Int8ForcePortable(bool portable);

/// A network with its affine, linear and convolution components in int8.
class Int8Nnet {
 public:
  /// Keeps a pointer to nnet (which must outlive this) for the components
  /// that stay in float.
  explicit Int8Nnet(const Nnet<BaseFloat> *nnet);
  /// Nnet::Feedforward over components [begin, end), int8 where it can.
  void Feedforward(const MatrixF &in, MatrixF *out, int32 begin, int32 end) const;
  int32 NumQuantized() const;

 private:
  // Components [begin, end) on these rows, one after the other.
  void RunComponents(const MatrixF &in, MatrixF *out, int32 begin, int32 end) const;
  struct ConvGeometry {
    int32 frames = 0, bins = 0, patch_bins = 0, step = 1, filters = 0, positions = 0;
  };
  const Nnet<BaseFloat> *nnet_;
  std::vector<std::unique_ptr<Int8Affine>> affine_;  // per component, or null
  std::vector<ConvGeometry> conv_;                  // per component (filters > 0: a convolution)
  mutable std::vector<MatrixF> outputs_;  // per component
  mutable std::unique_ptr<uint8_t[]> frame_q_, patch_q_;
  mutable std::unique_ptr<float[]> frame_scale_, patch_scale_;
  mutable size_t frame_q_cap_ = 0, patch_q_cap_ = 0, frame_scale_cap_ = 0,
                 patch_scale_cap_ = 0;
};

}  // namespace lipkit

#endif  // LIPKIT_NNET_NNET_INT8_H_
