# lipkit top-level Makefile.
#
#   make deps     install the Debian packages lipkit needs (utils/install_deps.sh)
#   make -j2      build every library into build/, every program into bin/
#                 and the C interface into lib/liblipkit.so
#   make test     build and run all unit tests and golden tests
#   make test-sanitize  build a second tree (build-asan/, bin-asan/) with
#                 AddressSanitizer, LeakSanitizer and UBSan and run the unit
#                 and golden tests against it (tests/run_sanitize.sh)
#   make bench    run the benchmarks under tests/bench/
#   make demo     deps, build, the face model, then egs/synth/s5/run.sh (quick:
#                 speech to a face video on synthetic data: about 6 minutes
#                 of build and 13 of recipe on 2 cores)
#   make clean    remove build/ and bin/ (and the sanitizer tree)
#
# The build is non-recursive: each src/<dir>/module.mk names its direct
# library dependencies (the library graph, written down only there) and the
# shared rules in src/rules.mk do the rest.

.PHONY: all programs test test-sanitize unittest goldentest bench deps clean demo
.DEFAULT_GOAL := all

include src/rules.mk

deps:
	bash utils/install_deps.sh

test: all $(ALL_TESTS)
	@bash tests/run_all.sh

# The sanitizer tree: the same sources, compiled at -O1 -g with ASan, LSan and
# UBSan (any finding aborts: -fno-sanitize-recover=all); the CPU flags of OPT
# are kept so that the arithmetic is the same as in bin/.
SAN_OPT := -O1 -g -fno-omit-frame-pointer -march=native -mno-avx512f -ffp-contract=off -fPIC -fno-semantic-interposition
SAN_CXXFLAGS := -fsanitize=address,undefined -fno-sanitize-recover=all

test-sanitize:
	$(MAKE) BUILD_DIR=build-asan BIN_DIR=bin-asan LIB_DIR=lib-asan OPT='$(SAN_OPT)' CXXFLAGS='$(SAN_CXXFLAGS)' all
	@bash tests/run_sanitize.sh

unittest: $(ALL_TESTS)
	@bash tests/run_unit.sh

goldentest: all
	@bash tests/run_golden.sh

bench: all
	@bash tests/bench/run_bench.sh

# The programs only (no unit tests), on every core.
programs: $(ALL_LIBS) $(ALL_BINS) $(SHARED_LIB)

demo: deps
	$(MAKE) -j$$(nproc) programs
	bash models/make-generic-model.sh
	cd egs/synth/s5 && ./run.sh --size $(or $(SIZE),quick)

clean:
	rm -rf build bin lib build-asan bin-asan lib-asan
