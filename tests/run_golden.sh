#!/usr/bin/env bash
# Runs golden-file test cases (see tests/README.md).
#   tests/run_golden.sh                 run every case under tests/
#   tests/run_golden.sh DIR...          run the given case directories
#   tests/run_golden.sh --regen DIR...  rewrite expected/ from the outputs
# Prints "golden: N passed, N failed" and exits non-zero on any failure.
# LIPKIT_BIN=DIR puts DIR instead of bin/ first on the cases' PATH (and
# exports LIPKIT_BIN, absolute, to them), e.g. bin-asan for
# `make test-sanitize`.  LIPKIT_SANITIZER_LOGS=1 (set by run_sanitize.sh)
# sends each case's sanitizer reports to files in its $OUT and fails the
# case if there are any, whatever its exit status.  LIPKIT_GOLDEN_TIMES=FILE
# appends each case's wall time to FILE ("time N s <case>").
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
bindir=$(cd "$root" && cd "${LIPKIT_BIN:-bin}" 2>/dev/null && pwd) ||
  { echo "LIPKIT_BIN=${LIPKIT_BIN:-bin}: no such directory" >&2; exit 1; }
export LIPKIT_BIN="$bindir"
san_logs=${LIPKIT_SANITIZER_LOGS:-0}
regen=false
if [ "${1:-}" = "--regen" ]; then regen=true; shift; fi
cases=()
if [ $# -gt 0 ]; then
  for d in "$@"; do cases+=("$(cd "$d" && pwd)"); done
else
  while IFS= read -r f; do cases+=("$(dirname "$f")"); done < \
    <(find "$root/tests" -path "$root/tests/bench" -prune -o -path "$root/tests/data" -prune -o -name cmd -type f -print | sort)
fi
pass=0; fail=0; failed=()
scratch=$(mktemp -d "${TMPDIR:-/tmp}/lipkit-golden.XXXXXX")
# A passing case's $OUT is removed at once; a failing one's is kept where it
# ran (its outputs may name their own paths) and the scratch directory stays
# for diagnosis.
trap '[ "$fail" -gt 0 ] || rm -rf "$scratch"' EXIT
for c in "${cases[@]}"; do
  name=${c#$root/tests/}
  out="$scratch/$(echo "$name" | tr / _)"
  mkdir -p "$out"
  want_rc=0; [ -f "$c/rc" ] && want_rc=$(tr -d ' \n' < "$c/rc")
  case_start=$SECONDS
  san_env=()
  if [ "$san_logs" = 1 ]; then
    # Outside $OUT (cases compare or list its files).
    san_dir="$out.san"; mkdir -p "$san_dir"
    san_env=(ASAN_OPTIONS="${ASAN_OPTIONS:-}:log_path=$san_dir/asan"
             UBSAN_OPTIONS="${UBSAN_OPTIONS:-}:log_path=$san_dir/ubsan")
  fi
  ( cd "$c" && export OUT="$out" DATA="$root/tests/data" CASE="$c" \
      PATH="$bindir:$root/utils:$PATH" LC_ALL=C OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 \
      ${san_env[@]+"${san_env[@]}"} && \
      bash -c "set -eo pipefail; source ./cmd" >"$out/stdout" 2>"$out/stderr" </dev/null )
  rc=$?
  msg=""
  if [ "$san_logs" = 1 ] && [ -n "$(ls -A "$san_dir" 2>/dev/null)" ]; then
    msg="sanitizer report (exit status $rc): $(cat "$san_dir"/* | grep -E 'ERROR|runtime error|SUMMARY' | head -3)
$(cat "$san_dir"/* | grep -E '^ +#[0-9]+ ' | grep -v -E 'libasan|libubsan|include/c\+\+/' | head -12)"
  elif [ "$rc" != "$want_rc" ]; then
    msg="exit status $rc, expected $want_rc"
  fi
  if $regen && [ -z "$msg" ] && [ -d "$c/expected" ]; then
    for f in "$c"/expected/*; do cp "$out/$(basename "$f")" "$f"; done
    echo "regenerated $name"
  fi
  if [ -z "$msg" ] && [ ! -d "$c/expected" ] && [ ! -f "$c/stderr" ] && [ ! -f "$c/check" ]; then
    msg="case checks nothing (needs expected/, stderr or check)"
  fi
  if [ -z "$msg" ] && [ -d "$c/expected" ]; then
    for f in "$c"/expected/*; do
      b=$(basename "$f")
      if [ ! -f "$out/$b" ]; then msg="missing output $b"; break; fi
      if ! cmp -s "$f" "$out/$b"; then
        msg="output $b differs from expected/$b:
$(diff <(head -c 20000 "$f" | cat -v) <(head -c 20000 "$out/$b" | cat -v) | head -20)"
        break
      fi
    done
  fi
  if [ -z "$msg" ] && [ -f "$c/stderr" ]; then
    while IFS= read -r pat; do
      [ -z "$pat" ] && continue
      if ! grep -Eq -- "$pat" "$out/stderr"; then msg="stderr does not match /$pat/"; break; fi
    done < "$c/stderr"
  fi
  if [ -z "$msg" ] && [ -f "$c/check" ]; then
    if ! ( cd "$c" && export OUT="$out" DATA="$root/tests/data" CASE="$c" \
        PATH="$bindir:$root/utils:$PATH" LC_ALL=C ${san_env[@]+"${san_env[@]}"} && \
        bash -c "set -eo pipefail; PS4='+ check line \$LINENO: '; set -x; source ./check" ) >"$out/check.log" 2>&1; then
      # The trace's last line of check is the command that failed.
      line=$(grep -E '^\++ check line [0-9]+: ' "$out/check.log" | tail -1 | cut -c1-400)
      msg="check failed at ${line#"${line%%check line*}"}
$(grep -vE '^\++ check line ' "$out/check.log" | tail -5)"
    fi
  fi
  if [ -z "$msg" ] && [ "$san_logs" = 1 ] && [ -n "$(ls -A "$san_dir" 2>/dev/null)" ]; then
    msg="sanitizer report in check: $(cat "$san_dir"/* | grep -E 'ERROR|runtime error|SUMMARY' | head -3)"
  fi
  [ -n "${LIPKIT_GOLDEN_TIMES:-}" ] && echo "time $((SECONDS - case_start)) s $name" >> "$LIPKIT_GOLDEN_TIMES"
  if [ -z "$msg" ]; then
    pass=$((pass + 1))
    rm -rf "$out"
    [ "$san_logs" = 1 ] && rm -rf "$san_dir"
  else
    fail=$((fail + 1)); failed+=("$name")
    echo "FAIL golden $name: $msg"
    echo "  stderr: $(tail -3 "$out/stderr" | cut -c1-300)"
    echo "  its \$OUT is kept: $out"
  fi
done
echo "golden: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
