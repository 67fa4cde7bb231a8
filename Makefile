# lipkit top-level Makefile.
#
#   make deps     install the Debian packages lipkit needs (utils/install_deps.sh)
#   make -j2      build every library into build/, every program into bin/
#                 and the C interface into lib/liblipkit.so
#   make test     build and run all unit tests and golden tests
#   make bench    run the benchmarks under tests/bench/
#   make demo     deps, build, the face model, then egs/synth/s5/run.sh (quick:
#                 speech to a face video on synthetic data: about 6 minutes
#                 of build and 13 of recipe on 2 cores)
#   make clean    remove build/ and bin/
#
# The build is non-recursive: each src/<dir>/module.mk names its direct
# library dependencies (the library graph, written down only there) and the
# shared rules in src/rules.mk do the rest.

.PHONY: all programs test unittest goldentest bench deps clean demo
.DEFAULT_GOAL := all

include src/rules.mk

deps:
	bash utils/install_deps.sh

test: all $(ALL_TESTS)
	@bash tests/run_all.sh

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
	rm -rf build bin lib
