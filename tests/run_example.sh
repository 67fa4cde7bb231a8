#!/usr/bin/env bash
# Runs the "e.g.:" line of a program's --help text, as written, in a data
# directory, and fails if it does not exit 0.  Used by the golden cases
# tests/<program>/usage-example/ so that every usage example stays runnable.
#   tests/run_example.sh <program> <directory>
set -euo pipefail
prog=$1
dir=$2
line=$("$prog" --help | sed -n 's/^e\.g\.: *//p' | head -1)
if [ -z "$line" ]; then
  echo "run_example.sh: $prog --help has no 'e.g.:' line" >&2
  exit 1
fi
echo "running in $dir: $line" >&2
cd "$dir"
bash -c "set -o pipefail; $line" > /dev/null
