#!/usr/bin/env bash
# make bench: runs every benchmark script in tests/bench/ (every *.sh but
# this one; BENCH=name runs only tests/bench/name.sh).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
status=0
for b in "$here"/*.sh; do
  [ "$(basename "$b")" = run_bench.sh ] && continue
  [ -n "${BENCH:-}" ] && [ "$(basename "$b" .sh)" != "$BENCH" ] && continue
  echo "== $(basename "$b")"
  bash "$b" || { echo "benchmark $(basename "$b") failed" >&2; status=1; }
done
exit $status
