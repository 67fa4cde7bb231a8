#!/usr/bin/env bash
# The whole GMM pipeline's wall time (issue target: under 30 minutes for a
# 2-hour corpus with nj=2): egs/synth/s5/local/run_gmm.sh with --nj 2 on a
# synthetic corpus of HOURS hours (default 2), from the corpus to the SAT
# alignments and the scores of every stage. Prints the wall time of each
# stage (corpus and features included, reported apart), the total, and the
# alignment scores; the load average before and after, since the machine
# may be shared.
#   bash tests/bench/gmm-pipeline-bench.sh            # 2 hours, about 40 min here
#   HOURS=0.25 bash tests/bench/gmm-pipeline-bench.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
hours=${HOURS:-2}
work=${WORK:-$root/tests/bench/work/gmm-pipeline}
rm -rf "$work"
mkdir -p "$work"
cd "$root/egs/synth/s5"
. ./path.sh
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -f "%e s wall, %U s user, %S s sys, peak RSS of one process %M kB" -o "$work/time" \
  local/run_gmm.sh --nj 2 --hours "$hours" --corpus "$work/corpus" --data "$work/data" \
    --exp "$work/exp" > "$work/log" 2>&1 || { tail -20 "$work/log"; exit 1; }
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
# Stage times from the recipe's "stage N: ... (S s elapsed)" lines.
grep -E '^local/run_gmm.sh: (stage|done)' "$work/log" | awk '
  { t = $0; sub(/.*\(/, "", t); sub(/ s elapsed\).*/, "", t)
    if (name != "") { printf "  %-40s %6d s\n", name, t - prev; if (name ~ /stage [2-6]/) gmm += t - prev }
    name = $0; sub(/^local\/run_gmm.sh: /, "", name); sub(/:.*/, "", name); prev = t }
  END { printf "GMM pipeline (stages 2-6: mono to SAT, alignments and scoring): %d s\n", gmm }'
echo "audio hours: $(awk '{s += $2} END {printf "%.2f", s / 3600}' "$work/data/train/utt2dur") train"
echo "total: $(cat "$work/time")"
column -t "$work/exp/gmm_scores.tsv"
