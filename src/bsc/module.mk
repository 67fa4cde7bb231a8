# bsc: blendshape coefficient names, post-processing (the paper's 4.2),
# error metrics, the Mann-Whitney U test, Live Link Face CSV, CSV and JSON.
LIB_DEPS_bsc := matrix util base
LIB_EXT_bsc :=
