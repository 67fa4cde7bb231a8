# tts: speech synthesis with phone timings through espeak-ng's C API, for the
# synthetic corpus of egs/synth.
LIB_DEPS_tts := base util
LIB_EXT_tts := -lespeak-ng
