#!/usr/bin/env bash
# make test: unit tests, then golden tests, then one summary line.
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
u=$(bash "$root/tests/run_unit.sh" | tee /dev/stderr | tail -1)
g=$(bash "$root/tests/run_golden.sh" | tee /dev/stderr | tail -1)
up=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
uf=$(echo "$u" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
gp=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\1/')
gf=$(echo "$g" | sed -E 's/.*: ([0-9]+) passed, ([0-9]+) failed/\2/')
p=$((up + gp)); f=$((uf + gf))
echo "$p passed, $f failed"
[ "$f" -eq 0 ]
