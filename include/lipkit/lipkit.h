/* lipkit/lipkit.h -- the C interface of lipkit's live lip sync, for game
 * engines and other hosts (Unity's P/Invoke, Unreal and Godot plugins call
 * a plain C interface like this one).  Link with -llipkit (lib/liblipkit.so).
 *
 * A stream turns speech, pushed in pieces of any size, into blendshape
 * coefficients (ARKit names, e.g. jawOpen), one frame every 1/frame_rate
 * seconds, each ready a bounded time after its audio (lipkit_look_ahead_ms).
 *
 *   lipkit_stream *s = lipkit_create("exp/regress_am", NULL);
 *   if (!s) { fprintf(stderr, "%s\n", lipkit_last_error()); return 1; }
 *   float w[64];
 *   while (capture(buf, &n))                   // your audio callback
 *     lipkit_push_s16(s, 16000, buf, n);
 *     while (lipkit_pull_frame(s, w, 64, &t) == 1) drive_face(t, w);
 *   lipkit_input_finished(s);                  // then pull the last frames
 *   lipkit_destroy(s);
 *
 * Every function that can fail returns a negative value (or NULL) and sets
 * the calling thread's lipkit_last_error().  No C++ exception ever crosses
 * this interface.  A stream may be used from one thread at a time; streams
 * are independent of each other.
 *
 * Licensed under the Apache License, Version 2.0 (see COPYING). */
#ifndef LIPKIT_LIPKIT_H_
#define LIPKIT_LIPKIT_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define LIPKIT_API __attribute__((visibility("default")))

typedef struct lipkit_stream lipkit_stream;

/* Opens a regressor directory (final.nnet, fbank.conf, target_names.txt,
 * optionally postprocess.conf, as egs/synth/s5/run.sh writes it).  options
 * may be NULL or a string of online-animate's model options, e.g.
 * "--postprocess=false" or "--postprocess-config=my.conf --causal-bias=false".
 * Returns NULL on failure. */
LIPKIT_API lipkit_stream *lipkit_create(const char *regressor_dir,
                                        const char *options);
LIPKIT_API void lipkit_destroy(lipkit_stream *s);

/* Pushes n mono samples at sample_rate Hz (any rate; resampled to the
 * model's).  The rate must not change within an utterance.  Returns 0, or
 * -1 on error. */
LIPKIT_API int lipkit_push_s16(lipkit_stream *s, int sample_rate,
                               const int16_t *samples, size_t n);
/* The same for float samples in [-1, 1]. */
LIPKIT_API int lipkit_push_f32(lipkit_stream *s, int sample_rate,
                               const float *samples, size_t n);
/* The utterance is over: the last frames become ready.  Returns 0 or -1. */
LIPKIT_API int lipkit_input_finished(lipkit_stream *s);
/* Starts a new utterance (frames not pulled are dropped).  Returns 0 or -1. */
LIPKIT_API int lipkit_reset(lipkit_stream *s);

/* Frames ready and not yet pulled (-1 on error). */
LIPKIT_API int lipkit_frames_ready(const lipkit_stream *s);
/* Takes the oldest ready frame: lipkit_num_names() values into values
 * (capacity at least that), its time in seconds into *time (may be NULL).
 * Returns 1 if a frame was taken, 0 if none is ready, -1 on error. */
LIPKIT_API int lipkit_pull_frame(lipkit_stream *s, float *values,
                                 int capacity, double *time);

/* The output: number of coefficients, and the name of coefficient j
 * (NULL if out of range); valid until lipkit_destroy. */
LIPKIT_API int lipkit_num_names(const lipkit_stream *s);
LIPKIT_API const char *lipkit_name(const lipkit_stream *s, int j);
/* Output frames per second (60 for the recipe's models). */
LIPKIT_API double lipkit_frame_rate(const lipkit_stream *s);
/* How far ahead of a frame's instant its audio must have arrived, in
 * milliseconds: the network's right context, the smoothing's, the frame. */
LIPKIT_API double lipkit_look_ahead_ms(const lipkit_stream *s);

/* Why the last failing call of this thread failed ("" if none did). */
LIPKIT_API const char *lipkit_last_error(void);
/* The library's version, e.g. "0.1". */
LIPKIT_API const char *lipkit_version(void);

#ifdef __cplusplus
}
#endif

#endif /* LIPKIT_LIPKIT_H_ */
