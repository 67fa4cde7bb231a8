# transformbin: acc-lda, est-lda, gmm-acc-mllt, est-mllt, gmm-transform-means,
# compose-transforms, gmm-est-fmllr.
BIN_LIBS_transformbin := transform gmm hmm matrix util base
