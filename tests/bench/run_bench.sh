#!/usr/bin/env bash
# make bench: runs every benchmark script in tests/bench/ (*-bench.sh).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
status=0
for b in "$here"/*-bench.sh; do
  echo "== $(basename "$b")"
  bash "$b" || { echo "benchmark $(basename "$b") failed" >&2; status=1; }
done
exit $status
