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

// Quantises one row of n floats to uint8 (offset 128) into q (k4 * 4
// bytes, the tail padded with 128, i.e. zero); returns the row's scale.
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

// The same with AVX-512 VNNI: 4 rows at a time share each 64-byte load of
// weights; a block's weights (k4 * 64 bytes) stay in cache over all rows.
__attribute__((target("avx512f,avx512bw,avx512vnni")))
void DotsVnni(const uint8_t *q, int64 rows, int32 k4, const int8_t *packed,
              int32 nblocks, int32_t *acc) {
  const int32 out_pad = nblocks * kBlock;
  const int64 stride = static_cast<int64>(k4) * 4;
  for (int32 b = 0; b < nblocks; ++b) {
    const int8_t *w = packed + static_cast<size_t>(b) * k4 * kBlock * 4;
    int64 r = 0;
    for (; r + 4 <= rows; r += 4) {
      const uint8_t *q0 = q + r * stride, *q1 = q0 + stride, *q2 = q1 + stride,
                    *q3 = q2 + stride;
      __m512i a0 = _mm512_setzero_si512(), a1 = a0, a2 = a0, a3 = a0;
      for (int32 k = 0; k < k4; ++k) {
        const __m512i wv = _mm512_loadu_si512(w + static_cast<size_t>(k) * 64);
        int32_t x0, x1, x2, x3;
        std::memcpy(&x0, q0 + 4 * k, 4);
        std::memcpy(&x1, q1 + 4 * k, 4);
        std::memcpy(&x2, q2 + 4 * k, 4);
        std::memcpy(&x3, q3 + 4 * k, 4);
        a0 = _mm512_dpbusd_epi32(a0, _mm512_set1_epi32(x0), wv);
        a1 = _mm512_dpbusd_epi32(a1, _mm512_set1_epi32(x1), wv);
        a2 = _mm512_dpbusd_epi32(a2, _mm512_set1_epi32(x2), wv);
        a3 = _mm512_dpbusd_epi32(a3, _mm512_set1_epi32(x3), wv);
      }
      _mm512_storeu_si512(acc + (r + 0) * out_pad + b * kBlock, a0);
      _mm512_storeu_si512(acc + (r + 1) * out_pad + b * kBlock, a1);
      _mm512_storeu_si512(acc + (r + 2) * out_pad + b * kBlock, a2);
      _mm512_storeu_si512(acc + (r + 3) * out_pad + b * kBlock, a3);
    }
    for (; r < rows; ++r) {
      const uint8_t *q0 = q + r * stride;
      __m512i a0 = _mm512_setzero_si512();
      for (int32 k = 0; k < k4; ++k) {
        int32_t x0;
        std::memcpy(&x0, q0 + 4 * k, 4);
        a0 = _mm512_dpbusd_epi32(
            a0, _mm512_set1_epi32(x0),
            _mm512_loadu_si512(w + static_cast<size_t>(k) * 64));
      }
      _mm512_storeu_si512(acc + r * out_pad + b * kBlock, a0);
    }
  }
}

bool DetectVnni() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
         __builtin_cpu_supports("avx512vnni");
}

}  // namespace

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
  const int32 padded = k4_ * 4, out_pad = nblocks_ * kBlock;
  q_.resize(static_cast<size_t>(rows) * padded);
  row_scale_.resize(rows);
  acc_.resize(static_cast<size_t>(rows) * out_pad);
  for (int64 r = 0; r < rows; ++r)
    row_scale_[r] = QuantizeRow(x + r * in_, in_, padded, q_.data() + r * padded);
  if (Int8UsesVnni())
    DotsVnni(q_.data(), rows, k4_, packed_.data(), nblocks_, acc_.data());
  else
    DotsPortable(q_.data(), rows, k4_, packed_.data(), nblocks_, acc_.data());
  for (int64 r = 0; r < rows; ++r) {
    const int32_t *a = acc_.data() + r * out_pad;
    float *yr = y + r * out_;
    const float sx = row_scale_[r];
    for (int32 o = 0; o < out_; ++o)
      yr[o] = static_cast<float>(a[o] - offset_[o]) * (sx * scale_[o]) + bias_[o];
  }
}

// ---------------------------------------------------------------------------

Int8Nnet::Int8Nnet(const Nnet<BaseFloat> *nnet)
    : nnet_(nnet), affine_(nnet->NumComponents()), conv_(nnet->NumComponents()) {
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
  const MatrixF *cur = &in;
  for (int32 c = begin; c < end; ++c) {
    MatrixF *dst = (c == end - 1) ? out : &scratch_[(c - begin) % 2];
    const Component<BaseFloat> &comp = nnet_->GetComponent(c);
    if (affine_[c] == nullptr) {
      comp.Propagate(*cur, dst);
    } else if (conv_[c].filters == 0) {
      dst->resize(cur->rows(), comp.OutputDim());
      affine_[c]->Forward(cur->data(), cur->rows(), dst->data());
    } else {
      const ConvGeometry &g = conv_[c];
      const int32 k = g.frames * g.patch_bins;
      const int64 n = cur->rows();
      patches_.resize(n * g.positions, k);
      for (int64 r = 0; r < n; ++r) {
        const float *src = cur->data() + r * cur->cols();
        for (int32 p = 0; p < g.positions; ++p) {
          float *d = patches_.data() + (r * g.positions + p) * k;
          for (int32 t = 0; t < g.frames; ++t)
            std::memcpy(d + t * g.patch_bins, src + p * g.step + t * g.bins,
                        sizeof(float) * g.patch_bins);
        }
      }
      dst->resize(n, comp.OutputDim());
      affine_[c]->Forward(patches_.data(), patches_.rows(), dst->data());
    }
    cur = dst;
  }
}

}  // namespace lipkit
