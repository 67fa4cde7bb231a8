# capi: the C interface of include/lipkit/lipkit.h over online's
# OnlineLipSync; linked with its whole library closure into lib/liblipkit.so
# (only the lipkit_* symbols exported: src/capi/lipkit.map).
LIB_DEPS_capi := online bsc nnet feat matrix util base
LIB_EXT_capi :=
