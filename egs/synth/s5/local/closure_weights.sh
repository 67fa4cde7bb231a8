#!/usr/bin/env bash
# local/closure_weights.sh: frame weights for nnet-regress --frame-weights
# that make the frames where the lips should close in speech count more.
# With --phones (a phones.ctm: the corpus's phone times, or a forced
# alignment's) a frame weighs --weight when it lies in one of
# --closure-phones (the bilabials p, b, m), and 1 otherwise.  Without it the
# labels' mouth opening is measured on the face model (bsc-eval-lips
# --opening-wspecifier, the 32 speech shapes) and a frame weighs --weight
# when the lips are closed (opening below --closed-mm) in a run of closed
# frames no longer than --max-closure seconds (a p, b or m, not a pause);
# that also weights the frames where the tracker closed the lips by mistake
# (an i or an I fitted a little too closed), so the phone times are better
# where there are any.  Under MAE a closure of four or five frames among
# open ones is what the median gives up first.
set -euo pipefail
weight=4
closed_mm=2
max_closure=0.3
frame_rate=60
face=""
phones=""
closure_phones="P B M"
usage="Usage: local/closure_weights.sh [options] <labels-rspecifier> <weights-wspecifier>
<labels-rspecifier>: 51-column BSC labels (e.g. scp:exp/av/train/bsc_fit.scp).
Options:
  --weight W         weight of a closed frame in speech (default $weight)
  --closed-mm MM     an opening below this is closed (default $closed_mm)
  --max-closure S    longer runs of closed frames are pauses, weight 1 (default $max_closure)
  --face MODEL       face model (default models/generic/generic.mdl)
  --phones CTM       weight the frames of --closure-phones in these phone times
                     (<utt> <channel> <start> <duration> <phone>) instead
  --closure-phones L the phones whose frames weigh --weight (default '$closure_phones')
e.g.: local/closure_weights.sh scp:exp/av/train/bsc_fit.scp ark:exp/av/train/closure_weights.ark"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
labels="$1"; out="$2"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "closure_weights.sh: $*" >&2; exit 1; }
[ -n "$face" ] || face="$root/models/generic/generic.mdl"
awk -v w="$weight" -v m="$max_closure" 'BEGIN { exit !(w >= 0 && w <= 1000 && m > 0 && m <= 10) }' ||
  err "--weight must be in [0, 1000] and --max-closure in (0, 10], got $weight and $max_closure"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
if [ -n "$phones" ]; then
  [ -s "$phones" ] || err "$phones is missing or empty"
  feat-to-len "$labels" ark,t:"$tmp/len.txt" 2> "$tmp/log" || err "could not read $labels: $(tail -2 "$tmp/log")"
  awk -v w="$weight" -v r="$frame_rate" -v list="$closure_phones" -v ctm="$phones" '
    BEGIN { n = split(list, pl, " "); for (i = 1; i <= n; i++) want[pl[i]] = 1 }
    NR == FNR { len[$1] = $2; order[++k] = $1; next }
    NF != 5 || $4 < 0 { printf "closure_weights.sh: %s line %d: expected <utt> <channel> <start> <duration> <phone>\n", ctm, FNR > "/dev/stderr"; bad = 1; exit 1 }
    ($1 in len) { seen[$1] = 1
      if ($5 in want) { a = int($3 * r + 0.5); b = int(($3 + $4) * r + 0.5); for (t = a; t < b; t++) hit[$1, t] = 1 } }
    END { if (bad) exit 1
      for (i = 1; i <= k; i++) { u = order[i]
        if (!(u in seen)) { printf "closure_weights.sh: no phones for %s in %s\n", u, ctm > "/dev/stderr"; exit 1 }
        printf "%s [", u; for (t = 0; t < len[u]; t++) { x = ((u, t) in hit); printf " %s", x ? w : 1; closed += x } print " ]"; frames += len[u] }
      printf "closure_weights.sh: %d of %d frames (%.1f%%) are in %s, weight %s\n", closed, frames, 100 * closed / (frames > 0 ? frames : 1), list, w > "/dev/stderr" }' \
    "$tmp/len.txt" "$phones" | copy-vector ark,t:- "$out" 2> "$tmp/log" || err "could not write $out: $(tail -2 "$tmp/log")"
  exit 0
fi
bsc-map-names --from-names="$root/conf/bsc_names_51.txt" --to-names="$root/conf/bsc_names_speech32.txt" \
  "$labels" ark:"$tmp/l32.ark" 2> "$tmp/log" || err "could not read $labels: $(tail -2 "$tmp/log")"
bsc-eval-lips --names="$root/conf/bsc_names_speech32.txt" --closed-mm="$closed_mm" \
  --opening-wspecifier=ark,t:"$tmp/opening.txt" "$face" ark:"$tmp/l32.ark" ark:"$tmp/l32.ark" \
  > /dev/null 2> "$tmp/log" || err "bsc-eval-lips failed: $(tail -2 "$tmp/log")"
awk -v w="$weight" -v c="$closed_mm" -v maxf="$(awk -v m="$max_closure" -v r="$frame_rate" 'BEGIN { print int(m * r + 0.5) }')" '
  { key = $1; n = 0
    for (i = 2; i <= NF; i++) if ($i != "[" && $i != "]") o[++n] = $i
    for (t = 1; t <= n; t++) wt[t] = 1
    for (t = 1; t <= n;) {
      if (o[t] + 0 >= c) { t++; continue }
      e = t; while (e <= n && o[e] + 0 < c) e++
      if (e - t <= maxf && t > 1 && e <= n) for (k = t; k < e; k++) { wt[k] = w; closed++ }
      t = e
    }
    printf "%s [", key; for (t = 1; t <= n; t++) printf " %s", wt[t]; print " ]"
    frames += n }
  END { printf "closure_weights.sh: %d of %d frames (%.1f%%) are closures in speech, weight %s\n", closed, frames, 100 * closed / (frames > 0 ? frames : 1), w > "/dev/stderr" }' \
  "$tmp/opening.txt" | copy-vector ark,t:- "$out" 2> "$tmp/log" || err "could not write $out: $(tail -2 "$tmp/log")"
