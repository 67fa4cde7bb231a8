# base: logging, errors, types, timer.  Depends on nothing.
LIB_DEPS_base :=
LIB_EXT_base :=
