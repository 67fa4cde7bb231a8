# eval: scoring of predicted BSCs on a face model (lip closure, opening,
# vertex error) against phone timings or a voice activity decision.
LIB_DEPS_eval := avsynth bsc face matrix util base
