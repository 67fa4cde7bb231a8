// feat/kaldi-sums.cc
//
// Licensed under the Apache License, Version 2.0 (see COPYING).
#include "feat/kaldi-sums.h"

#include <cmath>


namespace lipkit {

namespace {

// Four lanes summed as (l0 + l1) + (l2 + l3): two horizontal adds.
inline float HorizontalSum4(const float *l) {
  const float a = l[0] + l[1], b = l[2] + l[3];
  return a + b;
}

// OpenBLAS's Haswell sdot kernel on n (a multiple of 32) elements: four
// eight-lane accumulators, each lane a chain of fused multiply-adds.
float DotBlocks32(const float *x, const float *y, int32 n) {
  float acc[4][8] = {};
  for (int32 i = 0; i < n; i += 32)
    for (int32 r = 0; r < 4; r++)
      for (int32 j = 0; j < 8; j++)
        acc[r][j] = std::fma(x[i + 8 * r + j], y[i + 8 * r + j], acc[r][j]);
  float q[4][4];
  for (int32 r = 0; r < 4; r++)
    for (int32 j = 0; j < 4; j++) q[r][j] = acc[r][j] + acc[r][j + 4];
  float s[4];
  for (int32 j = 0; j < 4; j++) {
    const float a = q[0][j] + q[1][j], c = q[2][j] + q[3][j];
    s[j] = a + c;
  }
  return HorizontalSum4(s);
}

// OpenBLAS's Haswell sgemv_t 4x4 kernel for one of its four columns: n (a
// multiple of 4) elements; a first block of 4 if n has bit 2 set, one of 8
// if bit 3, then blocks of 16, into eight lanes by fused multiply-add.
float GemvColumnHaswell(const float *a, const float *x, int32 n) {
  float acc[8] = {};
  int32 i = 0;
  if (n & 4) {
    for (int32 j = 0; j < 4; j++) acc[j] = std::fma(a[j], x[j], acc[j]);
    i = 4;
  }
  if ((n - i) & 8) {
    for (int32 j = 0; j < 8; j++) acc[j] = std::fma(a[i + j], x[i + j], acc[j]);
    i += 8;
  }
  for (; i < n; i += 16) {
    for (int32 j = 0; j < 8; j++) acc[j] = std::fma(a[i + j], x[i + j], acc[j]);
    for (int32 j = 0; j < 8; j++)
      acc[j] = std::fma(a[i + 8 + j], x[i + 8 + j], acc[j]);
  }
  float l[4];
  for (int32 j = 0; j < 4; j++) l[j] = acc[j] + acc[j + 4];
  return HorizontalSum4(l);
}

// The SSE kernels for the last one or two columns: four lanes of separate
// multiplies and adds.
float GemvColumnSse(const float *a, const float *x, int32 n) {
  float l[4] = {};
  for (int32 i = 0; i < n; i += 4)
    for (int32 j = 0; j < 4; j++) l[j] = l[j] + a[i + j] * x[i + j];
  return HorizontalSum4(l);
}

}  // namespace

float KaldiDot(const float *x, const float *y, int32 n) {
  const int32 n1 = n & ~31;
  const float blocks = n1 > 0 ? DotBlocks32(x, y, n1) : 0.0f;
  // Kaldi's BLAS adds the rest one by one in double; in double the order
  // does not show once rounded to float, so four chains are used (speed).
  double d0 = 0.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;
  int32 i = n1;
  for (; i + 4 <= n; i += 4) {
    d0 += y[i] * x[i];
    d1 += y[i + 1] * x[i + 1];
    d2 += y[i + 2] * x[i + 2];
    d3 += y[i + 3] * x[i + 3];
  }
  for (; i < n; i++) d0 += y[i] * x[i];
  double dot = (d0 + d1) + (d2 + d3);
  dot += blocks;
  return static_cast<float>(dot);
}

float KaldiSum(const float *x, int32 n) {
  double d0 = 0.0, d1 = 0.0;
  int32 i = 0;
  for (; i + 4 <= n; i += 4) {
    d0 += x[i] + x[i + 1];
    d1 += x[i + 2] + x[i + 3];
  }
  for (; i + 2 <= n; i += 2) d0 += x[i] + x[i + 1];
  for (; i < n; i++) d0 += x[i];
  return static_cast<float>(d0 + d1);
}

void KaldiMatVec(const float *a, int32 rows, int32 cols, const float *x,
                 float *y) {
  // The transposed kernel walks the dot products (length cols) in a main
  // part that is a multiple of 4 and a tail of up to 3 elements.
  const int32 tail = cols & 3, main = cols - tail;
  const int32 groups = rows / 4;
  for (int32 r = 0; r < rows; r++) {
    const float *row = a + static_cast<size_t>(r) * cols;
    float v = 0.0f;
    if (main > 0)
      v = r < 4 * groups ? GemvColumnHaswell(row, x, main)
                         : GemvColumnSse(row, x, main);
    y[r] = v;
  }
  if (tail == 0) return;
  for (int32 r = 0; r < rows; r++) {
    const float *row = a + static_cast<size_t>(r) * cols + main;
    float t = row[0] * x[main];
    if (tail >= 2) t = t + row[1] * x[main + 1];
    if (tail >= 3) t = t + row[2] * x[main + 2];
    y[r] = y[r] + t;
  }
}

}  // namespace lipkit
