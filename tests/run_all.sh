#!/usr/bin/env bash
# make test: unit tests, then golden tests, then one summary line.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
# Each runner's report is shown as it runs and its last line kept.  (Not
# `tee /dev/stderr`: when stderr is a file, reopening it truncates it.)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
bash "$root/tests/run_unit.sh" | tee "$log"
u=$(tail -1 "$log")
bash "$root/tests/run_golden.sh" | tee "$log"
g=$(tail -1 "$log")
up=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
uf=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
gp=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
gf=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
p=$((up + gp)); f=$((uf + gf))
echo "$p passed, $f failed"
[ "$f" -eq 0 ]
