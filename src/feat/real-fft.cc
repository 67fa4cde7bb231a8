// feat/real-fft.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/real-fft.h"

#include <fftw3.h>

#include <cmath>

#include "base/log.h"


namespace lipkit {

RealFft::RealFft(int32 n, FftEngine engine) : n_(n) {
  if (n < 2 || n % 2 != 0)
    LK_ERR << "FFT size must be even and at least 2, got " << n
           << " (use an even frame length or --round-to-power-of-two)";
  const int32 half = n / 2;
  split_radix_ = engine == FftEngine::kKaldiSplitRadix && (half & (half - 1)) == 0;
  in_ = fftwf_alloc_real(n);
  out_ = reinterpret_cast<float *>(fftwf_alloc_complex(half));
  if (in_ == nullptr || out_ == nullptr)
    LK_ERR << "Out of memory allocating an FFT of size " << n;
  // w^k = exp(-2 pi i k / n) by repeated multiplication in float, exactly
  // as Kaldi makes them for every frame; made once here.
  {
    const float root_re = std::cos(static_cast<float>(-2.0 * M_PI / n));
    const float root_im = std::sin(static_cast<float>(-2.0 * M_PI / n));
    float kn_re = 1.0f, kn_im = 0.0f;
    twiddle_.resize(2 * (half / 2 + 1));
    for (int32 k = 1; 2 * k <= half; k++) {
      const float t_re = kn_re * root_re - kn_im * root_im;
      kn_im = kn_re * root_im + kn_im * root_re;
      kn_re = t_re;
      twiddle_[2 * k] = kn_re;
      twiddle_[2 * k + 1] = kn_im;
    }
  }
  re_.resize(half);
  im_.resize(half);
  if (!split_radix_) {
    fftwf_plan p = fftwf_plan_dft_1d(half, reinterpret_cast<fftwf_complex *>(in_),
                                     reinterpret_cast<fftwf_complex *>(out_),
                                     FFTW_FORWARD, FFTW_ESTIMATE);
    if (p == nullptr) LK_ERR << "FFTW could not plan an FFT of size " << half;
    plan_ = p;
    return;
  }
  while ((1 << logn_) < half) logn_++;
  work_re_.resize(half);
  work_im_.resize(half);
  bitrev_.resize(half);
  for (int32 i = 0; i < half; i++) {
    int32 r = 0;
    for (int32 b = 0; b < logn_; b++)
      if (i & (1 << b)) r |= 1 << (logn_ - 1 - b);
    bitrev_[i] = r;
  }
  // Twiddles of each level m = 2^i (i >= 4), for n = 1 .. m/4 - 1 except
  // m/8: cos, -(sin + cos), sin - cos of 2 pi n / m and of 3 * 2 pi n / m,
  // with the angle and the functions in float as Kaldi computes them.
  tables_.resize(logn_ + 1);
  for (int32 i = 4; i <= logn_; i++) {
    const int32 m = 1 << i, m4 = m / 4, m8 = m / 8, nel = m4 - 2;
    std::vector<float> &t = tables_[i];
    t.resize(6 * nel);
    int32 j = 0;
    for (int32 k = 1; k < m4; k++) {
      if (k == m8) continue;
      float ang = static_cast<float>(k * (2.0 * M_PI) / m);
      float c = std::cos(ang), s = std::sin(ang);
      t[j] = c;
      t[nel + j] = -(s + c);
      t[2 * nel + j] = s - c;
      ang = static_cast<float>(3 * k * (2.0 * M_PI) / m);
      c = std::cos(ang);
      s = std::sin(ang);
      t[3 * nel + j] = c;
      t[4 * nel + j] = -(s + c);
      t[5 * nel + j] = s - c;
      j++;
    }
  }
}

RealFft::~RealFft() {
  if (plan_ != nullptr) fftwf_destroy_plan(static_cast<fftwf_plan>(plan_));
  fftwf_free(in_);
  fftwf_free(out_);
}

namespace {

// Split-radix decimation in frequency, in place on separate real and
// imaginary parts; the output is in bit-reversed order.  The size 2^L is a
// template argument so that the recursion is resolved when compiling (no
// calls for the many small sub-transforms); the arithmetic is the same.
template <int L>
void SplitRadixLevel(float *xr, float *xi,
                     const std::vector<std::vector<float>> &tables) {
  (void)tables;
  if constexpr (L == 0) {
    (void)xr;
    (void)xi;
  } else if constexpr (L == 1) {
    float t = xr[0] + xr[1];
    xr[1] = xr[0] - xr[1];
    xr[0] = t;
    t = xi[0] + xi[1];
    xi[1] = xi[0] - xi[1];
    xi[0] = t;
  } else if constexpr (L == 2) {
    for (int32 a = 0; a < 2; a++) {
      float t = xr[a] + xr[a + 2];
      xr[a + 2] = xr[a] - xr[a + 2];
      xr[a] = t;
      t = xi[a] + xi[a + 2];
      xi[a + 2] = xi[a] - xi[a + 2];
      xi[a] = t;
    }
    float t = xr[0] + xr[1];
    xr[1] = xr[0] - xr[1];
    xr[0] = t;
    t = xi[0] + xi[1];
    xi[1] = xi[0] - xi[1];
    xi[0] = t;
    const float t1 = xr[2] + xi[3], t2 = xi[2] + xr[3];
    xi[2] = xi[2] - xr[3];
    xr[3] = xr[2] - xi[3];
    xr[2] = t1;
    xi[3] = t2;
  } else {
  constexpr int32 m = 1 << L, m2 = m / 2, m4 = m / 4, m8 = m / 8;
  // Butterflies of the first half against the second.
  for (int32 k = 0; k < m2; k++) {
    float t = xr[k] + xr[k + m2];
    xr[k + m2] = xr[k] - xr[k + m2];
    xr[k] = t;
    t = xi[k] + xi[k + m2];
    xi[k + m2] = xi[k] - xi[k + m2];
    xi[k] = t;
  }
  // Multiplication by -i of the last quarter, combined with its
  // butterfly against the third quarter.
  float *ar = xr + m2, *ai = xi + m2, *br = xr + m2 + m4, *bi = xi + m2 + m4;
  for (int32 k = 0; k < m4; k++) {
    const float t1 = ar[k] + bi[k], t2 = ai[k] + br[k];
    ai[k] = ai[k] - br[k];
    br[k] = ar[k] - bi[k];
    ar[k] = t1;
    bi[k] = t2;
  }
  // Twiddles w^k and w^3k on the two quarters, three multiplications each.
  const float sqhalf = static_cast<float>(M_SQRT1_2);
  const int32 nel = m4 - 2;
  const float *t = L >= 4 ? tables[L].data() : nullptr;
  // Table entry j belongs to k = j + 1 below m/8 and to k = j + 2 above it
  // (m/8 itself uses sqrt(1/2)); two branch-free loops that vectorize.
  auto rotate = [&](int32 k_begin, int32 k_end, int32 j_offset) {
    const float *c1 = t, *s1 = t + nel, *d1 = t + 2 * nel, *c3 = t + 3 * nel,
                *s3 = t + 4 * nel, *d3 = t + 5 * nel;
    for (int32 k = k_begin; k < k_end; k++) {
      const int32 j = k - j_offset;
      float u = c1[j] * (ar[k] + ai[k]);
      float v = s1[j] * ar[k] + u;
      ar[k] = d1[j] * ai[k] + u;
      ai[k] = v;
      u = c3[j] * (br[k] + bi[k]);
      v = s3[j] * br[k] + u;
      br[k] = d3[j] * bi[k] + u;
      bi[k] = v;
    }
  };
  if (t != nullptr) {
    rotate(1, m8, 1);
    rotate(m8 + 1, m4, 2);
  }
  {
    const int32 k = m8;
    float u = sqhalf * (ar[k] + ai[k]);
    ai[k] = sqhalf * (ai[k] - ar[k]);
    ar[k] = u;
    u = sqhalf * (bi[k] - br[k]);
    bi[k] = -sqhalf * (br[k] + bi[k]);
    br[k] = u;
  }
  SplitRadixLevel<L - 1>(xr, xi, tables);
  SplitRadixLevel<L - 2>(xr + m2, xi + m2, tables);
  SplitRadixLevel<L - 2>(xr + m2 + m4, xi + m2 + m4, tables);
  }
}

}  // namespace

void RealFft::SplitRadix(float *xr, float *xi, int32 logn) const {
  switch (logn) {
#define LK_SPLIT_RADIX_CASE(L) \
  case L:                      \
    SplitRadixLevel<L>(xr, xi, tables_); \
    break;
    LK_SPLIT_RADIX_CASE(0) LK_SPLIT_RADIX_CASE(1) LK_SPLIT_RADIX_CASE(2)
    LK_SPLIT_RADIX_CASE(3) LK_SPLIT_RADIX_CASE(4) LK_SPLIT_RADIX_CASE(5)
    LK_SPLIT_RADIX_CASE(6) LK_SPLIT_RADIX_CASE(7) LK_SPLIT_RADIX_CASE(8)
    LK_SPLIT_RADIX_CASE(9) LK_SPLIT_RADIX_CASE(10) LK_SPLIT_RADIX_CASE(11)
    LK_SPLIT_RADIX_CASE(12) LK_SPLIT_RADIX_CASE(13) LK_SPLIT_RADIX_CASE(14)
    LK_SPLIT_RADIX_CASE(15)
#undef LK_SPLIT_RADIX_CASE
    default:
      LK_ERR << "FFT of 2^" << logn + 1 << " points is too large";
  }
}



void RealFft::PowerSpectrum(float *power) {
  const int32 n = n_, n2 = n / 2;
  // B_k, the n/2-point complex FFT of x[2m] + i x[2m+1], in natural order
  // in re[k], im[k].
  float *re = re_.data(), *im = im_.data();
  if (split_radix_) {
    float *xr = work_re_.data(), *xi = work_im_.data();
    for (int32 k = 0; k < n2; k++) {
      xr[k] = in_[2 * k];
      xi[k] = in_[2 * k + 1];
    }
    SplitRadix(xr, xi, logn_);
    const int32 *rev = bitrev_.data();
    for (int32 k = 0; k < n2; k++) {
      re[k] = xr[rev[k]];
      im[k] = xi[rev[k]];
    }
  } else {
    fftwf_execute(static_cast<fftwf_plan>(plan_));
    for (int32 k = 0; k < n2; k++) {
      re[k] = out_[2 * k];
      im[k] = out_[2 * k + 1];
    }
  }
  // Split into the real spectrum: A_k = C_k + w^k D_k, w = exp(-2 pi i / n),
  // C_k = (B_k + conj B_{n/2-k}) / 2, D_k = -i (B_k - conj B_{n/2-k}) / 2.
  const float *tw = twiddle_.data();
  for (int32 k = 1; 2 * k <= n2; k++) {
    const float kn_re = tw[2 * k], kn_im = tw[2 * k + 1];
    const int32 p = k, q = n2 - k;
    const float ck_re = 0.5f * (re[p] + re[q]);
    const float ck_im = 0.5f * (im[p] - im[q]);
    const float dk_re = 0.5f * (im[p] + im[q]);
    const float dk_im = -0.5f * (re[p] - re[q]);
    float a_re = ck_re, a_im = ck_im;
    a_re += kn_re * dk_re - kn_im * dk_im;
    a_im += kn_re * dk_im + kn_im * dk_re;
    const int32 kd = n2 - k;
    if (kd != k) {
      float b_re = ck_re, b_im = -ck_im;
      b_re += -kn_re * dk_re - kn_im * -dk_im;
      b_im += -kn_re * -dk_im + kn_im * dk_re;
      power[kd] = b_re * b_re + b_im * b_im;
    }
    power[k] = a_re * a_re + a_im * a_im;
  }
  const float zeroth = re[0] + im[0], nyq = re[0] - im[0];
  power[0] = zeroth * zeroth;
  power[n2] = nyq * nyq;
}

}  // namespace lipkit
