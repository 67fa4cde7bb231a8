#!/usr/bin/env bash
# local/tune_postprocess.sh: chooses bsc-postprocess's scales on held-out
# subjects (the dev set, never the test set): a grid over --global-scale,
# --extra-scale and the bias window, each scored by lip vertex error against
# the truth, with closure at p/b/m and opening at vowels beside it.  Writes
# <out-dir>/grid.tsv and <out-dir>/best.conf: the lowest lip vertex error
# among the settings that keep closure at p/b/m and opening at vowels within
# 2 points of the raw output's (if none does, the lowest lip vertex error).
# (Trading one for the other does not carry over: on one dev subject a bias
# window bought closure with vowel opening and lost both, and lip vertex
# error, on the test subjects.)
set -euo pipefail
face=""
global_scales="0.9 1.0 1.1 1.25 1.5"
extra_scales="1.0 1.5 2.5"
bias_windows="0 30 60"
usage="Usage: local/tune_postprocess.sh [options] <regressor-dir> <av-data-dir> <av-labels-dir> <out-dir>
<av-data-dir>: feats.scp and phones.ctm of held-out (dev) subjects;
<av-labels-dir>: their bsc_true.scp.
Options:
  --face MODEL             face model (default models/generic/generic.mdl)
  --global-scales LIST     (default '$global_scales')
  --extra-scales LIST      factors on mouthPucker, mouthFunnel (default '$extra_scales')
  --bias-windows LIST      0 turns bias normalisation off (default '$bias_windows')
e.g.: local/tune_postprocess.sh exp/regress_am data/av/dev exp/av/dev exp/tune_pp"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
reg="$1"; data="$2"; labels="$3"; out="$4"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "tune_postprocess.sh: $*" >&2; exit 1; }
[ -n "$face" ] || face="$root/models/generic/generic.mdl"
n51="$root/conf/bsc_names_51.txt"
names="$reg/target_names.txt"
for f in "$reg/final.nnet" "$names" "$data/feats.scp" "$data/phones.ctm" "$labels/bsc_true.scp"; do
  [ -s "$f" ] || err "$f is missing or empty"
done
mkdir -p "$out/log"
nnet-forward "$reg/final.nnet" scp:"$data/feats.scp" ark:"$out/raw.ark" 2> "$out/log/forward.log" ||
  err "nnet-forward failed (see $out/log/forward.log)"
lips() {  # <bsc-rspecifier>: "lve bilabial vowel"
  bsc-eval-lips --length-tolerance=2 --ref-names="$n51" --pred-names="$names" "$face" \
    scp:"$labels/bsc_true.scp" "$1" "$data/phones.ctm" 2> "$out/log/lips.log" |
    awk '{ v[$1] = $2 } END { print v["lip-vertex-error-mm"], v["bilabial-closure-pred"], v["vowel-opening-pred"] }'
}
read -r lve0 bil0 vow0 <<< "$(lips ark:"$out/raw.ark")"
printf 'median\tbias_window\tglobal_scale\textra_scale\tlip_vertex_mm\tbilabial_closed\tvowel_open\n' > "$out/grid.tsv"
printf 'raw\t-\t-\t-\t%s\t%s\t%s\n' "$lve0" "$bil0" "$vow0" >> "$out/grid.tsv"
n=0
for b in $bias_windows; do
  for g in $global_scales; do
    for e in $extra_scales; do
      opts=(--median-window=5 --bias-window="$b" --bias-average-window=60 --global-scale="$g" --extra-scale="$e")
      bsc-postprocess "${opts[@]}" --names="$names" ark:"$out/raw.ark" ark:"$out/pp.ark" 2> "$out/log/pp.log" ||
        err "bsc-postprocess failed (see $out/log/pp.log)"
      read -r lve bil vow <<< "$(lips ark:"$out/pp.ark")"
      printf '5\t%s\t%s\t%s\t%s\t%s\t%s\n' "$b" "$g" "$e" "$lve" "$bil" "$vow" >> "$out/grid.tsv"
      n=$((n + 1))
    done
  done
done
best="$(awk -F'\t' -v b0="$bil0" -v v0="$vow0" 'NR > 2 && $6 >= b0 - 0.02 && $7 >= v0 - 0.02 && (best == "" || $5 < bl) { best = $0; bl = $5 }
  END { print best }' "$out/grid.tsv")"
[ -n "$best" ] || best="$(awk -F'\t' 'NR > 2 && (best == "" || $5 < bl) { best = $0; bl = $5 } END { print best }' "$out/grid.tsv")"
IFS=$'\t' read -r m b g e lve bil vow <<< "$best"
{
  echo "# bsc-postprocess settings chosen by local/tune_postprocess.sh on $data"
  echo "# (lip vertex error $lve mm, raw $lve0; closed at p/b/m $bil, raw $bil0; open at vowels $vow, raw $vow0)"
  echo "--median-window=$m"
  echo "--bias-window=$b"
  echo "--bias-average-window=60"
  echo "--bias-centered=true"
  echo "--global-scale=$g"
  echo "--extra-scale=$e"
  echo "--extra-scale-names=mouthPucker,mouthFunnel"
  echo "--clamp=true"
} > "$out/best.conf"
echo "tune_postprocess.sh: $n settings on $(wc -l < "$data/feats.scp") utterances; best: median $m, bias window $b," \
  "global scale $g, extra scale $e: lip vertex error $lve mm (raw $lve0); $out/best.conf" >&2
