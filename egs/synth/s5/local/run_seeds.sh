#!/usr/bin/env bash
# local/run_seeds.sh: the whole recipe once per seed (new voices, sentences,
# faces and network initialisations each time), each in its own mirror of
# the tree under <runs-dir>/seed<N>/ (links to the programs and scripts; its
# data/ and exp/ are its own, so tables that name their files by absolute
# path stay valid and a stage can be rerun there), and one table of the mean
# and standard deviation over the seeds of every figure of
# exp/eval/results.tsv and exp/animate/real.tsv: one seed is noise.
set -euo pipefail
seeds="1 2 3"
size=quick
runs=runs
usage="Usage: local/run_seeds.sh [--seeds 'N...'] [--size S] [--runs DIR] [-- run.sh options]
Writes <runs>/seed<N>/lipkit/egs/synth/s5/{data,exp,...} (rerun a stage with
cd there && ./run.sh --seed N --stage K), <runs>/seed<N>.log and
<runs>/results.md (mean +- standard deviation over the seeds).
e.g.: local/run_seeds.sh --seeds '1 2 3' --size quick"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
[ "${1:-}" = "--" ] && shift
s5="$(cd "$here/.." && pwd)"
root="$(cd "$s5/../../.." && pwd)"
cd "$s5"
export LC_ALL=C
err() { echo "run_seeds.sh: $*" >&2; exit 1; }
mkdir -p "$runs"
runs="$(cd "$runs" && pwd)"
# <runs>/seed<N>/lipkit: the layout run.sh expects, by links.
mirror() {
  local m="$runs/seed$1/lipkit"
  mkdir -p "$m/egs/synth/s5"
  for d in bin conf models utils; do ln -sfn "$root/$d" "$m/$d"; done
  ln -sfn "$root/egs/steps" "$m/egs/steps"
  for f in local conf run.sh path.sh cmd.sh; do ln -sfn "$s5/$f" "$m/egs/synth/s5/$f"; done
  ln -sfn ../../steps "$m/egs/synth/s5/steps"
  ln -sfn ../../../utils "$m/egs/synth/s5/utils"
  echo "$m/egs/synth/s5"
}
for s in $seeds; do
  [[ "$s" =~ ^[0-9]+$ ]] || err "seeds are numbers, got '$s'"
  d="$(mirror "$s")"
  if [ -s "$d/exp/eval/results.tsv" ]; then
    echo "run_seeds.sh: seed $s already done ($d)" >&2; continue
  fi
  echo "run_seeds.sh: seed $s, --size $size, in $d; log in $runs/seed$s.log" >&2
  start=$(date +%s)
  ( cd "$d" && ./run.sh --size "$size" --seed "$s" "$@" ) > "$runs/seed$s.log" 2>&1 ||
    err "seed $s failed (see $runs/seed$s.log)"
  echo "run_seeds.sh: seed $s done in $(( $(date +%s) - start )) s" >&2
done
# Mean and standard deviation (n - 1) of each column, per system.
summarise() {  # <tsv-name> <key-columns>
  local f="$1" k="$2"
  for s in $seeds; do cat "$runs/seed$s/lipkit/egs/synth/s5/exp/$f"; done | awk -F'\t' -v k="$k" -v n="$(echo $seeds | wc -w)" '
    FNR == 1 && !h { h = $0; nc = NF; for (i = 1; i <= NF; i++) name[i] = $i; next }
    $0 == h { next }
    { key = $1; for (i = 2; i <= k; i++) key = key "\t" $i
      if (!(key in seen)) { seen[key] = 1; order[++no] = key }
      for (i = k + 1; i <= nc; i++) if ($i ~ /^-?[0-9.]+$/) { s1[key, i] += $i; s2[key, i] += $i * $i; c[key, i]++ } }
    END {
      printf "|"; for (i = 1; i <= nc; i++) printf " %s |", name[i]; print ""
      printf "|"; for (i = 1; i <= nc; i++) printf "---|"; print ""
      for (o = 1; o <= no; o++) { key = order[o]; printf "| %s |", key
        for (i = k + 1; i <= nc; i++) {
          m = c[key, i] ? s1[key, i] / c[key, i] : 0
          v = c[key, i] > 1 ? (s2[key, i] - c[key, i] * m * m) / (c[key, i] - 1) : 0
          if (c[key, i] == 0) printf " - |"; else printf " %.4f +- %.4f |", m, sqrt(v > 0 ? v : 0) }
        print "" } }' | sed 's/\t/ | /g'
}
{
  echo "Mean +- standard deviation over seeds $seeds (--size $size); n = the seeds where a figure is defined."
  echo
  summarise eval/results.tsv 1
  echo
  echo "Real recordings (pauses and speech from the energy VAD):"
  echo
  summarise animate/real.tsv 2 | grep -E '^(\| (clip|all) |\|---)'
} > "$runs/results.md"
cat "$runs/results.md"
