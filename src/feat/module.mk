# feat: wave input (libsndfile), resampling (libsoxr), framing and windows,
# FFT (FFTW3 single precision), mel banks, filterbank and MFCC features,
# deltas, splicing, CMVN and small feature-matrix operations.
LIB_DEPS_feat := matrix util base
LIB_EXT_feat := -lsndfile -lsoxr -lfftw3f
# Kaldi's reference features are computed with every float product rounded
# on its own; fused multiply-adds (which -march=native allows the compiler
# to form) change the low-energy bins by up to 1e-4.  Products are kept
# separate in this library; the few fused multiply-adds that Kaldi's BLAS
# kernels do are written out (std::fma in kaldi-sums.cc).
build/obj/feat/%.o: LIPKIT_CXXFLAGS += -ffp-contract=off -O3
