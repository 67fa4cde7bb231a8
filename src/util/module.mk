# util: option parsing, Kaldi-compatible I/O and tables, text utilities.
LIB_DEPS_util := base
LIB_EXT_util := -lz
