#!/usr/bin/env bash
# make test-sanitize: the unit tests and the golden tests against the
# sanitizer build (build-asan/, bin-asan/: AddressSanitizer, LeakSanitizer
# and UndefinedBehaviorSanitizer, every finding fatal), then one summary
# line `N passed, N failed`.
#
# A sanitizer report fails the case that produced it even when the case
# expects the program to fail (the reports go to files, see run_golden.sh).
# The golden cases listed in tests/sanitize-exclude.txt (recipes run end to
# end, the slowest cases) are left out, and the list is printed.
#   tests/run_sanitize.sh            everything
#   tests/run_sanitize.sh DIR...     only these golden cases (no unit tests)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
export LIPKIT_BUILD="$root/build-asan" LIPKIT_BIN="$root/bin-asan" LIPKIT_LIB="$root/lib-asan"
# C programs the tests compile against lib-asan/liblipkit.so need the runtimes too.
export LIPKIT_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all"
for d in "$LIPKIT_BUILD/test" "$LIPKIT_BIN"; do
  [ -d "$d" ] || { echo "$d missing: build it with make test-sanitize" >&2; exit 1; }
done
# halt_on_error and a distinct exit code: a finding cannot pass for the
# error exit (1) a bad-input case expects.  detect_leaks: LeakSanitizer at
# exit.  The suppressions name system libraries only, never lipkit code.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:exitcode=86:abort_on_error=0:detect_stack_use_after_return=0:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0:exitcode=86"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:exitcode=86"
export LIPKIT_SANITIZER_LOGS=1

start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
up=0; uf=0
if [ $# -eq 0 ]; then
  bash "$root/tests/run_unit.sh" | tee "$log"
  u=$(tail -1 "$log")
  up=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
  uf=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
fi
unit_end=$(date +%s)

# The exclusion list: one case directory (relative to tests/, a shell glob)
# per line, '#' comments.
excl=()
while IFS= read -r line; do
  line=${line%%#*}; line=$(echo "$line" | tr -d ' \t')
  [ -n "$line" ] && excl+=("$line")
done < "$root/tests/sanitize-exclude.txt"
cases=()
if [ $# -gt 0 ]; then
  for d in "$@"; do cases+=("$(cd "$d" && pwd)"); done
else
  while IFS= read -r f; do cases+=("$(dirname "$f")"); done < \
    <(find "$root/tests" -path "$root/tests/bench" -prune -o -path "$root/tests/data" -prune -o -name cmd -type f -print | sort)
fi
run=(); skipped=()
for c in "${cases[@]}"; do
  name=${c#$root/tests/}
  skip=false
  for pat in "${excl[@]}"; do
    # shellcheck disable=SC2053
    if [[ $name == $pat ]]; then skip=true; break; fi
  done
  if $skip; then skipped+=("$name"); else run+=("$c"); fi
done
echo "sanitize: ${#skipped[@]} golden cases excluded (tests/sanitize-exclude.txt):"
for s in "${skipped[@]}"; do echo "  excluded: $s"; done
gp=0; gf=0
if [ ${#run[@]} -gt 0 ]; then
  bash "$root/tests/run_golden.sh" "${run[@]}" | tee "$log"
  g=$(tail -1 "$log")
  gp=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
  gf=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
fi
end=$(date +%s)
echo "sanitize: unit tests $((unit_end - start)) s, golden tests $((end - unit_end)) s"
p=$((up + gp)); f=$((uf + gf))
echo "$p passed, $f failed"
[ "$f" -eq 0 ]
