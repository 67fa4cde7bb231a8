#!/usr/bin/env bash
# tests/bench/synth_corpus.sh: how fast egs/synth makes its corpus.
#   tests/bench/synth_corpus.sh [num-speakers [utts-per-speaker [nj [runs]]]]
# Makes the corpus `runs` times (default 3) and prints, per run and as the
# median, the audio made, the wall time, the CPU time (user + sys of every
# process, /usr/bin/time) and both as multiples of real time, the synthesis
# jobs' own wall time (make_corpus.sh's log line), and the load average
# before and after each run: on a shared machine the wall figures move with
# the load, the CPU figures much less. Needs bin/espeak-synth and
# bin/flite-synth (make).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
spk="${1:-20}"; utts="${2:-10}"; nj="${3:-2}"; runs="${4:-3}"
work="$(mktemp -d "${TMPDIR:-/tmp}/synth-bench.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cd "$root/egs/synth/s5"
. ./path.sh
load() { cut -d' ' -f1 /proc/loadavg; }
printf 'synth corpus: %d speakers x %d utterances, --nj %d, %d runs, %d cores\n' "$spk" "$utts" "$nj" "$runs" "$(nproc)"
for r in $(seq "$runs"); do
  rm -rf "$work/corpus" "$work/data"
  l0="$(load)"
  /usr/bin/time -f "%e %U %S" -o "$work/time" \
    local/make_corpus.sh --num-speakers "$spk" --utts-per-speaker "$utts" --nj "$nj" "$work/corpus" "$work/data" 2> "$work/log"
  read -r wall user sys < "$work/time"
  audio="$(cat "$work"/data/*/utt2dur | awk '{ s += $2 } END { printf "%.1f", s }')"
  synth="$(sed -n 's/.* in \([0-9.]*\) s of synthesis.*/\1/p' "$work/log")"
  echo "$r $audio $wall $user $sys $synth $l0 $(load)" >> "$work/runs"
  awk -v r="$r" '{ if ($1 == r) printf "  run %d: audio %.1f s; wall %.2f s (%.0fx real time), synthesis jobs %.2f s; cpu %.2f s (%.0fx real time per core, %.2f ms per s of audio); load %s -> %s\n",
    $1, $2, $3, $2 / $3, $6, $4 + $5, $2 / ($4 + $5), 1000 * ($4 + $5) / $2, $7, $8 }' "$work/runs"
done
# Medians of wall, cpu and synthesis over the runs.
med() { sort -n | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
audio="$(awk 'NR == 1 { print $2 }' "$work/runs")"
wall="$(awk '{ print $3 }' "$work/runs" | med)"
cpu="$(awk '{ print $4 + $5 }' "$work/runs" | med)"
synth="$(awk '{ print $6 }' "$work/runs" | med)"
loads="$(awk '{ printf "%s%s-%s", (NR > 1 ? ", " : ""), $7, $8 }' "$work/runs")"
awk -v a="$audio" -v w="$wall" -v c="$cpu" -v s="$synth" -v l="$loads" 'BEGIN {
  printf "  median: wall %.2f s = %.0fx real time (synthesis jobs %.2f s = %.0fx); cpu %.2f s = %.0fx real time per core; load averages %s\n",
    w, a / w, s, a / s, c, a / c, l }'
