# avsynth: the synthetic audio-visual world of egs/synth (ground-truth BSC
# trajectories from phone timings, speech-independent face and head motion).
LIB_DEPS_avsynth := bsc matrix util base
LIB_EXT_avsynth :=
