# src/rules.mk -- shared build rules, included by the top-level Makefile.
#
# A library directory src/<lib>/ has a module.mk that sets
#   LIB_DEPS_<lib> := <libs it uses directly>
#   LIB_EXT_<lib>  := <external -l flags it needs>
# Every *.cc in it except *-test.cc goes into build/lib/lib<lib>.a;
# every *-test.cc is a GoogleTest program linked against the library.
#
# A program directory src/<name>bin/ has a module.mk that sets
#   BIN_LIBS_<name>bin := <libs its programs use directly>
# and every *.cc in it becomes bin/<name>.

CXX ?= g++
# Where objects, libraries, unit tests and programs go.  `make test-sanitize`
# builds a second tree with BUILD_DIR=build-asan BIN_DIR=bin-asan.
BUILD_DIR ?= build
BIN_DIR ?= bin
# -mno-avx512f: GCC 12 reports false -Wuninitialized warnings inside Eigen's
# AVX-512 packet math (log/exp); AVX2 is kept, and OpenBLAS and FFTW choose
# their own kernels at run time, so the large products still use AVX-512.
# -ffp-contract=off: no fused multiply-add contraction, so arithmetic written
# to follow Kaldi's rounds as Kaldi's does (Kaldi is built without FMA).
# -fPIC -fno-semantic-interposition: every object can also go into
# lib/liblipkit.so (the C interface), and calls within the library are
# still inlined as in a plain executable.
OPT ?= -O2 -march=native -mno-avx512f -ffp-contract=off -fPIC -fno-semantic-interposition
CXXFLAGS ?=
CPPFLAGS += -Isrc -Iinclude -isystem /usr/include/eigen3 -DEIGEN_NO_DEBUG
LIPKIT_CXXFLAGS := -std=c++17 $(OPT) -Wall -Wextra -MMD -MP -pthread $(CXXFLAGS)
LDLIBS_COMMON := -pthread
GTEST_LIBS := -lgtest -lgtest_main -pthread

MODULES := $(sort $(wildcard src/*/module.mk))
include $(MODULES)

ALL_DIRS := $(patsubst src/%/module.mk,%,$(MODULES))
BIN_DIRS := $(filter %bin,$(ALL_DIRS))
LIB_DIRS := $(filter-out %bin,$(ALL_DIRS))

# Transitive closure of library dependencies.
lib_closure = $(sort $(1) $(foreach d,$(1),$(call lib_closure,$(LIB_DEPS_$(d)))))
lib_files = $(patsubst %,$(BUILD_DIR)/lib/lib%.a,$(1))
lib_ext = $(sort $(foreach d,$(1),$(LIB_EXT_$(d))))
link_libs = -Wl,--start-group $(call lib_files,$(1)) -Wl,--end-group $(call lib_ext,$(1))

ALL_LIBS :=
ALL_TESTS :=
ALL_BINS :=

# Objects depend on the compiler flags: a change of OPT or CXXFLAGS rebuilds
# everything instead of linking objects compiled two ways.
FLAGS_STAMP := $(BUILD_DIR)/.flags
FLAGS_NOW := $(CXX) $(CPPFLAGS) $(LIPKIT_CXXFLAGS)
$(shell mkdir -p $(BUILD_DIR); [ "$$(cat $(FLAGS_STAMP) 2>/dev/null)" = '$(FLAGS_NOW)' ] || echo '$(FLAGS_NOW)' > $(FLAGS_STAMP))

$(BUILD_DIR)/obj/%.o: src/%.cc $(FLAGS_STAMP)
	@mkdir -p $(dir $@)
	$(CXX) $(CPPFLAGS) $(LIPKIT_CXXFLAGS) -c $< -o $@

define lib_template
$(1)_SRCS := $$(filter-out %-test.cc,$$(wildcard src/$(1)/*.cc))
$(1)_OBJS := $$(patsubst src/%.cc,$(BUILD_DIR)/obj/%.o,$$($(1)_SRCS))
$(1)_TESTSRCS := $$(wildcard src/$(1)/*-test.cc)
$(1)_CLOSURE := $$(call lib_closure,$(1))
$(BUILD_DIR)/lib/lib$(1).a: $$($(1)_OBJS)
	@mkdir -p $(BUILD_DIR)/lib
	rm -f $$@ && ar rcs $$@ $$^
ALL_LIBS += $(BUILD_DIR)/lib/lib$(1).a
$$(foreach t,$$($(1)_TESTSRCS),$$(eval $$(call test_template,$(1),$$(basename $$(notdir $$(t))))))
endef

define test_template
$(BUILD_DIR)/test/$(1)/$(2): $(BUILD_DIR)/obj/$(1)/$(2).o $$(call lib_files,$$($(1)_CLOSURE))
	@mkdir -p $$(dir $$@)
	$(CXX) $(LIPKIT_CXXFLAGS) $$< -o $$@ $$(call link_libs,$$($(1)_CLOSURE)) $(GTEST_LIBS) $(LDLIBS_COMMON)
ALL_TESTS += $(BUILD_DIR)/test/$(1)/$(2)
endef

define bin_template
$(1)_SRCS := $$(wildcard src/$(1)/*.cc)
$(1)_CLOSURE := $$(call lib_closure,$$(BIN_LIBS_$(1)))
$$(foreach s,$$($(1)_SRCS),$$(eval $$(call prog_template,$(1),$$(basename $$(notdir $$(s))))))
endef

define prog_template
$(BIN_DIR)/$(2): $(BUILD_DIR)/obj/$(1)/$(2).o $$(call lib_files,$$($(1)_CLOSURE))
	@mkdir -p $(BIN_DIR)
	$(CXX) $(LIPKIT_CXXFLAGS) $$< -o $$@ $$(call link_libs,$$($(1)_CLOSURE)) $(LDLIBS_COMMON)
ALL_BINS += $(BIN_DIR)/$(2)
endef

$(foreach d,$(LIB_DIRS),$(eval $(call lib_template,$(d))))
$(foreach d,$(BIN_DIRS),$(eval $(call bin_template,$(d))))

# The C interface (include/lipkit/lipkit.h) as a shared library: the capi
# library and its closure, exporting only the lipkit_* functions.
# LIB_DIR: lib, or lib-asan for the sanitizer tree.
LIB_DIR ?= lib
SHARED_LIB := $(LIB_DIR)/liblipkit.so
$(SHARED_LIB): $(call lib_files,$(capi_CLOSURE)) src/capi/lipkit.map
	@mkdir -p $(LIB_DIR)
	$(CXX) -shared $(LIPKIT_CXXFLAGS) -o $@ -Wl,--version-script=src/capi/lipkit.map \
	  -Wl,--no-undefined -Wl,--whole-archive build/lib/libcapi.a -Wl,--no-whole-archive \
	  $(call link_libs,$(capi_CLOSURE)) $(LDLIBS_COMMON)

all: $(ALL_LIBS) $(ALL_BINS) $(SHARED_LIB) $(ALL_TESTS)

-include $(shell find $(BUILD_DIR)/obj -name '*.d' 2>/dev/null)
