#!/usr/bin/env bash
# Runs every GoogleTest program under build/test and counts test cases.
# Prints "unit: N passed, N failed"; exits non-zero on any failure.
# LIPKIT_BUILD=DIR runs the tests of another build tree (DIR/test), e.g.
# build-asan for `make test-sanitize`.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$root" && cd "${LIPKIT_BUILD:-build}" 2>/dev/null && pwd) ||
  { echo "LIPKIT_BUILD=${LIPKIT_BUILD:-build}: no such directory" >&2; exit 1; }
pass=0; fail=0
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
log=$(mktemp "${TMPDIR:-/tmp}/lipkit-unit.XXXXXX")
trap 'rm -f "$log"' EXIT
while IFS= read -r t; do
  ( cd "$root" && "$t" --gtest_brief=1 ) >"$log" 2>&1
  rc=$?
  p=$(grep -E '^\[  PASSED  \] [0-9]+ test' "$log" | grep -oE '[0-9]+' | head -1)
  f=$(grep -E '^\[  FAILED  \] [0-9]+ test' "$log" | grep -oE '[0-9]+' | head -1)
  p=${p:-0}; f=${f:-0}
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
    f=1; echo "FAIL unit ${t#$root/}: exited with status $rc"; tail -20 "$log"
  elif [ "$f" -gt 0 ]; then
    echo "FAIL unit ${t#$root/}:"; grep -E '^\[  FAILED  \]|Failure|Expected|Which is|actual' "$log" | head -40
  fi
  pass=$((pass + p)); fail=$((fail + f))
done < <(find "$build/test" -type f -name '*-test' -perm -u+x 2>/dev/null | sort)
echo "unit: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
