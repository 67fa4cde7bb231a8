#!/usr/bin/env bash
# Checks the weights animation of a .glb against the same curves exported as
# CSV (bsc-export --format=csv: frame,time,<names>):
#   compare-glb-csv.sh <file.glb> <file.csv> <start-time> [<end-time>]
# Key t must be at <start-time> + the CSV's time of frame t (within 1e-6 s)
# with every named weight equal to the CSV value (within 1e-6); with
# <end-time> there must be one more key there, holding the last frame.
set -euo pipefail
glb=$1 csv=$2 start=$3 end=${4:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
names=$(head -1 "$csv" | cut -d, -f3-)
node "$here/gltf-dump.js" "$glb" weights "$names" | tail -n +2 > "$glb.weights"
awk -F, -v start="$start" -v end="$end" '
  function abs(x) { return x < 0 ? -x : x }
  NR == FNR { if (FNR > 1) { n++; for (i = 2; i <= NF; i++) v[n, i] = $i; nf = NF } next }
  { k++
    f = (k <= n) ? k : n
    want_t = (k <= n) ? start + v[f, 2] : end
    if (k > n && (end == "" || k > n + 1)) { print "extra key " k " at " $1; bad = 1; exit 1 }
    if (abs($1 - want_t) > 1e-6) { print "key " k ": time " $1 ", expected " want_t; bad = 1; exit 1 }
    for (i = 2; i <= NF; i++)
      if (abs($i - v[f, i + 1]) > 1e-6) { print "key " k " column " i ": " $i " vs " v[f, i + 1]; bad = 1; exit 1 }
  }
  END { if (bad) exit 1
        want = n + (end != "" ? 1 : 0)
        if (k != want) { print k " keys, expected " want; exit 1 }
        print "compare-glb-csv: " k " keys x " (nf - 2) " weights agree" }' "$csv" "$glb.weights"
