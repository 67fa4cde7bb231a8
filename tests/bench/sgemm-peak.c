/* SGEMM peak of this machine through OpenBLAS: the median GFLOP/s of
 * square row-major products C = A * B^T, as the network layers call it.
 *   sgemm-peak <n> <repeats> <threads> */
#include <cblas.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}
int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 1024, reps = argc > 2 ? atoi(argv[2]) : 9;
  openblas_set_num_threads(argc > 3 ? atoi(argv[3]) : 1);
  float *a = malloc(sizeof(float) * n * n), *b = malloc(sizeof(float) * n * n),
        *c = malloc(sizeof(float) * n * n);
  double *g = malloc(sizeof(double) * reps);
  for (long i = 0; i < (long)n * n; i++) {
    a[i] = (float)(i % 7) * 0.1f;
    b[i] = (float)(i % 5) * 0.1f;
  }
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, n, n, n, 1, a, n, b, n,
              0, c, n);
  for (int r = 0; r < reps; r++) {
    double t = now();
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, n, n, n, 1, a, n, b,
                n, 0, c, n);
    g[r] = 2.0 * n * n * (double)n / (now() - t) / 1e9;
  }
  qsort(g, reps, sizeof(double), cmp);
  printf("%.1f\n", g[reps / 2]);
  return c[1] < 0;  /* keep the result live */
}
