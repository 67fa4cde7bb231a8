# gmm: diagonal GMMs, statistics, maximum-likelihood EM, mixing up, and the
# acoustic model (one GMM per pdf).
LIB_DEPS_gmm := hmm matrix util base
