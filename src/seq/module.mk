# seq: sequence-discriminative training: phone n-gram language models
# estimated from alignments, the lattice-free denominator graph over pdfs,
# forward-backward with accuracy propagation (state-level minimum Bayes
# risk) and the per-utterance sMBR trainer.
LIB_DEPS_seq := nnet hmm tree matrix util base
