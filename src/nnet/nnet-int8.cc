// nnet/nnet-int8.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "nnet/nnet-int8.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "base/log.h"

namespace lipkit {

namespace {

constexpr int32 kBlock = 16;  // outputs per block: one zmm of int32 sums

// acc[r * out_pad + o] = sum_k q[r][k] * w[o][k], exactly, portable.
void DotsPortable(const uint8_t *q, int64 rows, int32 k4, const int8_t *packed,
                  int32 nblocks, int32_t *acc) {
  const int32 out_pad = nblocks * kBlock;
  for (int64 r = 0; r < rows; ++r) {
    const uint8_t *qr = q + r * k4 * 4;
    for (int32 b = 0; b < nblocks; ++b) {
      const int8_t *w = packed + static_cast<size_t>(b) * k4 * kBlock * 4;
      int32_t s[kBlock] = {0};
      for (int32 k = 0; k < k4; ++k)
        for (int32 o = 0; o < kBlock; ++o)
          for (int32 j = 0; j < 4; ++j)
            s[o] += static_cast<int32_t>(qr[4 * k + j]) *
                    static_cast<int32_t>(w[(k * kBlock + o) * 4 + j]);
      std::memcpy(acc + r * out_pad + b * kBlock, s, sizeof(s));
    }
  }
}

// The same with AVX-512 VNNI.  Rows go in tiles that stay in the L2 cache
// while every block of weights streams past them once; within a tile, 4
// rows x 2 blocks of 16 outputs are summed at a time (8 accumulators), so
// each 64-byte load of weights feeds 4 vpdpbusd and each broadcast 2.
__attribute__((target("avx512f,avx512bw,avx512vnni")))
void DotsVnni(const uint8_t *q, int64 rows, int32 k4, const int8_t *packed,
              int32 nblocks, int32_t *acc) {
  const int32 out_pad = nblocks * kBlock;
  const int64 stride = static_cast<int64>(k4) * 4;
  const size_t block_bytes = static_cast<size_t>(k4) * kBlock * 4;
  const int64 tile = std::max<int64>(4, (256 * 1024) / std::max<int64>(stride, 1) / 4 * 4);
  for (int64 r0 = 0; r0 < rows; r0 += tile) {
    const int64 r1 = std::min(rows, r0 + tile);
    for (int32 b = 0; b < nblocks; b += 2) {
      const int8_t *w0 = packed + b * block_bytes;
      const bool two = b + 1 < nblocks;
      const int8_t *w1 = two ? w0 + block_bytes : w0;
      int64 r = r0;
      for (; r + 4 <= r1; r += 4) {
        const uint8_t *q0 = q + r * stride, *q1 = q0 + stride, *q2 = q1 + stride,
                      *q3 = q2 + stride;
        __m512i a00 = _mm512_setzero_si512(), a10 = a00, a20 = a00, a30 = a00;
        __m512i a01 = a00, a11 = a00, a21 = a00, a31 = a00;
        for (int32 k = 0; k < k4; ++k) {
          const __m512i v0 = _mm512_loadu_si512(w0 + static_cast<size_t>(k) * 64);
          const __m512i v1 = _mm512_loadu_si512(w1 + static_cast<size_t>(k) * 64);
          int32_t x0, x1, x2, x3;
          std::memcpy(&x0, q0 + 4 * k, 4);
          std::memcpy(&x1, q1 + 4 * k, 4);
          std::memcpy(&x2, q2 + 4 * k, 4);
          std::memcpy(&x3, q3 + 4 * k, 4);
          const __m512i b0 = _mm512_set1_epi32(x0), b1 = _mm512_set1_epi32(x1),
                        b2 = _mm512_set1_epi32(x2), b3 = _mm512_set1_epi32(x3);
          a00 = _mm512_dpbusd_epi32(a00, b0, v0);
          a10 = _mm512_dpbusd_epi32(a10, b1, v0);
          a20 = _mm512_dpbusd_epi32(a20, b2, v0);
          a30 = _mm512_dpbusd_epi32(a30, b3, v0);
          a01 = _mm512_dpbusd_epi32(a01, b0, v1);
          a11 = _mm512_dpbusd_epi32(a11, b1, v1);
          a21 = _mm512_dpbusd_epi32(a21, b2, v1);
          a31 = _mm512_dpbusd_epi32(a31, b3, v1);
        }
        int32_t *o = acc + r * out_pad + b * kBlock;
        _mm512_storeu_si512(o, a00);
        _mm512_storeu_si512(o + out_pad, a10);
        _mm512_storeu_si512(o + 2 * out_pad, a20);
        _mm512_storeu_si512(o + 3 * out_pad, a30);
        if (two) {
          _mm512_storeu_si512(o + kBlock, a01);
          _mm512_storeu_si512(o + out_pad + kBlock, a11);
          _mm512_storeu_si512(o + 2 * out_pad + kBlock, a21);
          _mm512_storeu_si512(o + 3 * out_pad + kBlock, a31);
        }
      }
      for (; r < r1; ++r) {
        const uint8_t *q0 = q + r * stride;
        __m512i a0 = _mm512_setzero_si512(), a1 = a0;
        for (int32 k = 0; k < k4; ++k) {
          int32_t x0;
          std::memcpy(&x0, q0 + 4 * k, 4);
          const __m512i bx = _mm512_set1_epi32(x0);
          a0 = _mm512_dpbusd_epi32(a0, bx, _mm512_loadu_si512(w0 + static_cast<size_t>(k) * 64));
          a1 = _mm512_dpbusd_epi32(a1, bx, _mm512_loadu_si512(w1 + static_cast<size_t>(k) * 64));
        }
        int32_t *o = acc + r * out_pad + b * kBlock;
        _mm512_storeu_si512(o, a0);
        if (two) _mm512_storeu_si512(o + kBlock, a1);
      }
    }
  }
}

bool DetectVnni() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vnni");
}

}  // namespace

float QuantizeRow(const float *x, int32 n, int32 padded, uint8_t *q) {
  float amax = 0.0f;
  for (int32 k = 0; k < n; ++k) {
    if (!std::isfinite(x[k]))
      LK_ERR << "int8 network: a non-finite input value (" << x[k] << ")";
    amax = std::max(amax, std::fabs(x[k]));
  }
  if (amax == 0.0f) {
    std::memset(q, 128, padded);
    return 1.0f;
  }
  const float inv = 127.0f / amax;
  for (int32 k = 0; k < n; ++k)
    q[k] = static_cast<uint8_t>(static_cast<int32>(std::nearbyint(x[k] * inv)) + 128);
  std::memset(q + n, 128, padded - n);
  return amax / 127.0f;
}

bool g_force_portable = false;

bool Int8UsesVnni() {
  static const bool vnni = DetectVnni();
  return vnni && !g_force_portable;
}

void Int8ForcePortable(bool portable) { g_force_portable = portable; }

Int8Affine::Int8Affine(const MatrixF &weights, const VectorF &bias)
    : in_(weights.cols()), out_(weights.rows()) {
  if (bias.size() != 0 && bias.size() != out_)
    LK_ERR << "int8 affine: " << bias.size() << " biases for " << out_ << " outputs";
  if (!weights.allFinite() || !bias.allFinite())
    LK_ERR << "int8 affine: non-finite weights or biases";
  k4_ = (in_ + 3) / 4;
  nblocks_ = (out_ + kBlock - 1) / kBlock;
  packed_.assign(static_cast<size_t>(nblocks_) * k4_ * kBlock * 4, 0);
  scale_.assign(nblocks_ * kBlock, 0.0f);
  offset_.assign(nblocks_ * kBlock, 0);
  bias_.assign(nblocks_ * kBlock, 0.0f);
  for (int32 o = 0; o < out_; ++o) {
    const float amax = weights.row(o).cwiseAbs().maxCoeff();
    const float s = amax > 0.0f ? amax / 127.0f : 1.0f;
    scale_[o] = s;
    bias_[o] = bias.size() ? bias(o) : 0.0f;
    int32_t sum = 0;
    const int32 b = o / kBlock, oo = o % kBlock;
    for (int32 k = 0; k < in_; ++k) {
      const int32 v = static_cast<int32>(std::nearbyint(weights(o, k) / s));
      const int8_t w8 = static_cast<int8_t>(std::min(127, std::max(-127, v)));
      packed_[((static_cast<size_t>(b) * k4_ + k / 4) * kBlock + oo) * 4 + k % 4] = w8;
      sum += w8;
    }
    offset_[o] = 128 * sum;
  }
}

void Int8Affine::Forward(const float *x, int64 rows, float *y) const {
  const int32 padded = k4_ * 4;
  uint8_t *q = GrowBuffer(&q_, &q_cap_, static_cast<size_t>(rows) * padded);
  float *scales = GrowBuffer(&row_scale_, &scale_cap_, rows);
  for (int64 r = 0; r < rows; ++r)
    scales[r] = QuantizeRow(x + r * in_, in_, padded, q + r * padded);
  ForwardQuantized(q, scales, rows, y);
}

void Int8Affine::ForwardQuantized(const uint8_t *q, const float *row_scales,
                                  int64 rows, float *y) const {
  const int32 out_pad = nblocks_ * kBlock;
  int32_t *acc = GrowBuffer(&acc_, &acc_cap_, static_cast<size_t>(rows) * out_pad);
  if (Int8UsesVnni())
    DotsVnni(q, rows, k4_, packed_.data(), nblocks_, acc);
  else
    DotsPortable(q, rows, k4_, packed_.data(), nblocks_, acc);
  const int32_t *__restrict offset = offset_.data();
  const float *__restrict scale = scale_.data();
  const float *__restrict bias = bias_.data();
  const int32 out = out_;
  for (int64 r = 0; r < rows; ++r) {
    const int32_t *__restrict a = acc + r * out_pad;
    float *__restrict yr = y + r * out;
    const float sx = row_scales[r];
    for (int32 o = 0; o < out; ++o)
      yr[o] = static_cast<float>(a[o] - offset[o]) * (sx * scale[o]) + bias[o];
  }
}

// ---------------------------------------------------------------------------

Int8Nnet::Int8Nnet(const Nnet<BaseFloat> *nnet)
    : nnet_(nnet),
      affine_(nnet->NumComponents()),
      conv_(nnet->NumComponents()),
      outputs_(nnet->NumComponents()) {
  for (int32 c = 0; c < nnet->NumComponents(); ++c) {
    const Component<BaseFloat> &comp = nnet->GetComponent(c);
    if (const auto *a = dynamic_cast<const AffineComponent<BaseFloat> *>(&comp)) {
      affine_[c].reset(new Int8Affine(a->weights(), a->bias()));
    } else if (const auto *conv =
                   dynamic_cast<const TimeFreqConvolution<BaseFloat> *>(&comp)) {
      ConvGeometry &g = conv_[c];
      g.frames = conv->NumFrames();
      g.bins = conv->NumBins();
      g.patch_bins = conv->PatchBins();
      g.step = conv->PatchStep();
      g.filters = conv->NumFilters();
      g.positions = conv->NumPositions();
      affine_[c].reset(new Int8Affine(conv->weights(), conv->bias()));
    }
  }
}

int32 Int8Nnet::NumQuantized() const {
  int32 n = 0;
  for (const auto &a : affine_) n += a != nullptr;
  return n;
}

void Int8Nnet::Feedforward(const MatrixF &in, MatrixF *out, int32 begin,
                           int32 end) const {
  if (end < 0) end = nnet_->NumComponents();
  LK_ASSERT(begin >= 0 && begin <= end && end <= nnet_->NumComponents());
  if (in.cols() != nnet_->DimAt(begin))
    LK_ERR << "Input has dim " << in.cols() << ", the network expects "
           << nnet_->DimAt(begin);
  if (begin == end) {
    *out = in;
    return;
  }
  // Runs of frame-local components go through in blocks of kRows rows, so
  // that the activations stay in the cache (rows are independent there,
  // and each is quantised on its own: the result does not depend on it).
  constexpr int64 kRows = 256;
  MatrixF staged[2];
  const MatrixF *cur = &in;
  int32 c = begin, which = 0;
  while (c < end) {
    int32 c1 = c;
    while (c1 < end && nnet_->GetComponent(c1).IsFrameLocal()) ++c1;
    if (c1 == c) c1 = c + 1;  // a splice: whole rows at once
    MatrixF *dst = (c1 == end) ? out : &staged[which];
    which = 1 - which;
    if (c1 == c + 1 || cur->rows() <= kRows) {
      RunComponents(*cur, dst, c, c1);
    } else {
      dst->resize(cur->rows(), nnet_->DimAt(c1));
      MatrixF block, block_out;
      for (int64 r = 0; r < cur->rows(); r += kRows) {
        const int64 n = std::min(kRows, cur->rows() - r);
        block = cur->middleRows(r, n);
        RunComponents(block, &block_out, c, c1);
        dst->middleRows(r, n) = block_out;
      }
    }
    cur = dst;
    c = c1;
  }
}

void Int8Nnet::RunComponents(const MatrixF &in, MatrixF *out, int32 begin,
                             int32 end) const {
  const MatrixF *cur = &in;
  for (int32 c = begin; c < end; ++c) {
    // One buffer per component, so that utterances of one length reuse
    // their memory instead of mapping fresh pages layer after layer.
    MatrixF *dst = (c == end - 1) ? out : &outputs_[c];
    const Component<BaseFloat> &comp = nnet_->GetComponent(c);
    if (affine_[c] == nullptr) {
      comp.Propagate(*cur, dst);
    } else if (conv_[c].filters == 0) {
      dst->resize(cur->rows(), comp.OutputDim());
      affine_[c]->Forward(cur->data(), cur->rows(), dst->data());
    } else {
      // Each spliced frame is quantised once (one scale for all its
      // patches), then the patches are cut from its bytes.
      const ConvGeometry &g = conv_[c];
      const Int8Affine &a = *affine_[c];
      const int32 in_dim = cur->cols(), padded = a.PaddedInputDim();
      const int64 n = cur->rows(), np = n * g.positions;
      uint8_t *fq = GrowBuffer(&frame_q_, &frame_q_cap_, static_cast<size_t>(n) * in_dim);
      float *fs = GrowBuffer(&frame_scale_, &frame_scale_cap_, n);
      uint8_t *pq = GrowBuffer(&patch_q_, &patch_q_cap_, static_cast<size_t>(np) * padded);
      float *ps = GrowBuffer(&patch_scale_, &patch_scale_cap_, np);
      const int32 k = g.frames * g.patch_bins;
      for (int64 r = 0; r < n; ++r) {
        fs[r] = QuantizeRow(cur->data() + r * in_dim, in_dim, in_dim, fq + r * in_dim);
        for (int32 p = 0; p < g.positions; ++p) {
          uint8_t *d = pq + (r * g.positions + p) * padded;
          const uint8_t *s = fq + r * in_dim + p * g.step;
          for (int32 t = 0; t < g.frames; ++t)
            std::memcpy(d + t * g.patch_bins, s + t * g.bins, g.patch_bins);
          std::memset(d + k, 128, padded - k);
          ps[r * g.positions + p] = fs[r];
        }
      }
      dst->resize(n, comp.OutputDim());
      a.ForwardQuantized(pq, ps, np, dst->data());
    }
    cur = dst;
  }
}

}  // namespace lipkit
