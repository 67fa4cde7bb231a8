/* lipsync_pcm.c -- the C interface in a few lines: raw 16-bit mono PCM on
 * stdin, blendshape coefficients on stdout as they become ready (CSV:
 * frame,time,<names>).  Build and run from the top of lipkit:
 *   cc -Iinclude egs/live/c/lipsync_pcm.c -Llib -llipkit -Wl,-rpath,$PWD/lib -o lipsync_pcm
 *   sox speech.wav -t raw -r 16000 -e signed -b 16 -c 1 - | ./lipsync_pcm exp/regress_am 16000
 * Licensed under the Apache License, Version 2.0 (see COPYING). */
#include <stdio.h>
#include <stdlib.h>

#include "lipkit/lipkit.h"

static void print_ready(lipkit_stream *s, float *w, int dim) {
  double t;
  while (lipkit_pull_frame(s, w, dim, &t) == 1) {
    printf("%d,%.6f", (int)(t * lipkit_frame_rate(s) + 0.5), t);
    for (int j = 0; j < dim; j++) printf(",%.9g", w[j]);
    printf("\n");
  }
  fflush(stdout);
}

int main(int argc, char **argv) {
  if (argc < 2 || argc > 3) {
    fprintf(stderr, "usage: %s <regressor-dir> [sample-rate] < pcm\n", argv[0]);
    return 1;
  }
  const int rate = argc == 3 ? atoi(argv[2]) : 16000;
  lipkit_stream *s = lipkit_create(argv[1], NULL);
  if (s == NULL) {
    fprintf(stderr, "%s\n", lipkit_last_error());
    return 1;
  }
  const int dim = lipkit_num_names(s);
  float *w = malloc(sizeof(float) * dim);
  fprintf(stderr, "lipkit %s: %d coefficients at %g fps, look-ahead %.1f ms\n",
          lipkit_version(), dim, lipkit_frame_rate(s), lipkit_look_ahead_ms(s));
  printf("frame,time");
  for (int j = 0; j < dim; j++) printf(",%s", lipkit_name(s, j));
  printf("\n");
  int16_t pcm[160];
  size_t n;
  while ((n = fread(pcm, sizeof(int16_t), 160, stdin)) > 0) {
    if (lipkit_push_s16(s, rate, pcm, n) != 0) {
      fprintf(stderr, "%s\n", lipkit_last_error());
      return 1;
    }
    print_ready(s, w, dim);
  }
  if (lipkit_input_finished(s) != 0) {
    fprintf(stderr, "%s\n", lipkit_last_error());
    return 1;
  }
  print_ready(s, w, dim);
  free(w);
  lipkit_destroy(s);
  return 0;
}
