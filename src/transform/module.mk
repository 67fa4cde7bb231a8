# transform: feature transforms estimated from GMM statistics: LDA, MLLT
# (semi-tied covariance), fMLLR (constrained MLLR), composing transforms,
# and the alignment-driven frame grouping and silence weighting they share.
LIB_DEPS_transform := gmm hmm matrix util base
