# hmm: HMM topologies, transition model, training graphs, Viterbi alignment
# and forward-backward.
LIB_DEPS_hmm := tree matrix util base
