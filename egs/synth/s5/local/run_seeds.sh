#!/usr/bin/env bash
# local/run_seeds.sh: the whole recipe once per seed (new voices, sentences,
# faces and network initialisations each time), each run's directories kept
# under <runs-dir>/seed<N>/, and one table of the mean and standard deviation
# over the seeds of every figure of exp/eval/results.tsv and
# exp/animate/real.tsv: one seed is noise.
set -euo pipefail
seeds="1 2 3"
size=quick
runs=runs
usage="Usage: local/run_seeds.sh [--seeds 'N...'] [--size S] [--runs DIR] [-- run.sh options]
Writes <runs>/seed<N>/{data,exp,corpus,corpus_av,feats}, <runs>/seed<N>.log
and <runs>/results.md (mean +- standard deviation over the seeds).
e.g.: local/run_seeds.sh --seeds '1 2 3' --size quick"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
[ "${1:-}" = "--" ] && shift
cd "$here/.."
export LC_ALL=C
err() { echo "run_seeds.sh: $*" >&2; exit 1; }
mkdir -p "$runs"
for s in $seeds; do
  [[ "$s" =~ ^[0-9]+$ ]] || err "seeds are numbers, got '$s'"
  if [ -s "$runs/seed$s/exp/eval/results.tsv" ]; then
    echo "run_seeds.sh: seed $s already done ($runs/seed$s)" >&2; continue
  fi
  for d in data exp corpus corpus_av feats; do
    [ -e "$d" ] && err "$d/ exists: move it away first (run.sh writes there)"
  done
  echo "run_seeds.sh: seed $s, --size $size; log in $runs/seed$s.log" >&2
  start=$(date +%s)
  ./run.sh --size "$size" --seed "$s" "$@" > "$runs/seed$s.log" 2>&1 ||
    { mkdir -p "$runs/seed$s.failed"; mv data exp corpus corpus_av feats "$runs/seed$s.failed/" 2> /dev/null || true
      err "seed $s failed (see $runs/seed$s.log)"; }
  mkdir -p "$runs/seed$s"
  mv data exp corpus corpus_av feats "$runs/seed$s/"
  echo "run_seeds.sh: seed $s done in $(( $(date +%s) - start )) s" >&2
done
# Mean and standard deviation (n - 1) of each column, per system.
summarise() {  # <tsv-name> <key-columns>
  local f="$1" k="$2"
  for s in $seeds; do cat "$runs/seed$s/exp/$f"; done | awk -F'\t' -v k="$k" -v n="$(echo $seeds | wc -w)" '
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
