# featbin: compute-lmfb, compute-mfcc, add-deltas, splice-feats, CMVN tools,
# feature-matrix tools, wav-to-duration and extract-segments.
BIN_LIBS_featbin := feat matrix util base
