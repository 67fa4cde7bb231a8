#!/usr/bin/env bash
# tests/bench/synth_corpus.sh: how fast egs/synth makes its corpus.
#   tests/bench/synth_corpus.sh [num-speakers [utts-per-speaker [nj]]]
# Prints the audio made, wall time and CPU time (user + sys of every process)
# and both as multiples of real time. Needs bin/espeak-synth (make).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
spk="${1:-20}"; utts="${2:-10}"; nj="${3:-2}"
work="$(mktemp -d "${TMPDIR:-/tmp}/synth-bench.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cd "$root/egs/synth/s5"
. ./path.sh
/usr/bin/time -f "%e %U %S" -o "$work/time" \
  local/make_corpus.sh --num-speakers "$spk" --utts-per-speaker "$utts" --nj "$nj" "$work/corpus" "$work/data" 2> "$work/log"
read -r wall user sys < "$work/time"
audio="$(cat "$work"/data/*/utt2dur | awk '{ s += $2 } END { printf "%.1f", s }')"
awk -v a="$audio" -v w="$wall" -v u="$user" -v s="$sys" -v n="$spk" -v m="$utts" -v j="$nj" -v l="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN {
  printf "synth corpus: %d speakers x %d utterances, --nj %d, load average %s at the end\n", n, m, j, l
  printf "  audio %.1f s; wall %.1f s (%.0fx real time); cpu %.1f s (%.0fx real time per core)\n", a, w, a / w, u + s, a / (u + s) }'
