/* The C interface's failures: NULL or -1, a message naming the problem,
 * nothing thrown across the boundary. */
#include <stdio.h>
#include <string.h>

#include "lipkit/lipkit.h"

static int failures = 0;
#define CHECK(cond) do { if (!(cond)) { printf("FAILED line %d: %s\n", __LINE__, #cond); failures++; } } while (0)

int main(int argc, char **argv) {
  (void)argc;
  lipkit_stream *bad = lipkit_create("/nonexistent/regressor", NULL);
  CHECK(bad == NULL);
  CHECK(strstr(lipkit_last_error(), "/nonexistent/regressor/final.nnet is missing") != NULL);
  printf("missing: %s\n", lipkit_last_error());
  CHECK(lipkit_create(argv[1], "--no-such-option=1") == NULL);
  printf("option: %s\n", lipkit_last_error());
  CHECK(lipkit_create(argv[1], "postprocess=false") == NULL);
  CHECK(lipkit_push_s16(NULL, 16000, NULL, 0) == -1);
  CHECK(strstr(lipkit_last_error(), "NULL") != NULL);

  lipkit_stream *s = lipkit_create(argv[1], "--postprocess=false");
  CHECK(s != NULL);
  CHECK(lipkit_num_names(s) == 32);
  CHECK(strcmp(lipkit_name(s, 3), "jawOpen") == 0);
  CHECK(lipkit_name(s, 32) == NULL);
  CHECK(lipkit_look_ahead_ms(s) > 191.6 && lipkit_look_ahead_ms(s) < 191.7);
  int16_t pcm[16000];
  for (int i = 0; i < 16000; i++) pcm[i] = (int16_t)((i * 7919) % 6000 - 3000);
  CHECK(lipkit_push_s16(s, 16000, pcm, 16000) == 0);
  CHECK(lipkit_frames_ready(s) > 30);
  float w[32], small[4];
  CHECK(lipkit_pull_frame(s, small, 4, NULL) == -1);
  printf("capacity: %s\n", lipkit_last_error());
  CHECK(lipkit_push_s16(s, 8000, pcm, 100) == -1);  /* the rate changed */
  printf("rate: %s\n", lipkit_last_error());
  CHECK(lipkit_input_finished(s) == 0);
  int pulled = 0;
  double t = -1;
  while (lipkit_pull_frame(s, w, 32, &t) == 1) pulled++;
  CHECK(pulled == 59);  /* 1 s at 60 fps: frames whose 25 ms fit (snip-edges) */
  CHECK(t > 0.96 && t < 0.97);  /* the last is frame 58 */
  CHECK(lipkit_pull_frame(s, w, 32, &t) == 0);
  CHECK(lipkit_push_s16(s, 16000, pcm, 10) == -1);  /* after the end */
  CHECK(lipkit_reset(s) == 0);
  float f[1600];
  for (int i = 0; i < 1600; i++) f[i] = pcm[i] / 32768.0f;
  CHECK(lipkit_push_f32(s, 16000, f, 1600) == 0);
  CHECK(lipkit_input_finished(s) == 0);
  CHECK(lipkit_frames_ready(s) == 5);
  lipkit_destroy(s);
  lipkit_destroy(NULL);
  printf("%d failures\n", failures);
  return failures != 0;
}
