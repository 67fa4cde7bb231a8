#!/usr/bin/env bash
# local/make_vad_dir.sh: the acoustic model's gates beside a regressor: the
# AM (am.nnet), the transition model of its pdfs (final.mdl), the silence
# phones (silence.csl) and the bilabial phones p, b, m in every word
# position (bilabial.csl), with the options of the two decisions
# (compute-vad-from-posteriors): silence.conf for the rest gate (pauses) and
# bilabial.conf for the closure gate (lips closed where the AM hears p, b,
# m; its threshold, window and dilation were chosen on the dev subjects),
# and closure_pose.txt, the face the closure gate moves to (the PP pose of
# conf/visemes_arkit.txt: lips pressed together, as the truth has them at
# p, b, m), for bsc-postprocess --closure-pose.  local/animate.sh,
# local/evaluate.sh and local/score_real.sh read them (local/am_gates.sh).
set -euo pipefail
usage="Usage: local/make_vad_dir.sh <am-dir> <ali-dir> <lang-dir> <out-dir>
<am-dir>/final.nnet: the acoustic model (softmax over the pdfs of
<ali-dir>/final.mdl); <lang-dir>/phones.txt and phones/silence.csl.
e.g.: local/make_vad_dir.sh exp/dnn exp/tri3_ali_aug data/lang exp/regress_am/vad"
if [ $# -ne 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
am="$1"; ali="$2"; lang="$3"; out="$4"
err() { echo "make_vad_dir.sh: $*" >&2; exit 1; }
root="$(cd "$(dirname "$0")/../../../.." && pwd)"
for f in "$am/final.nnet" "$ali/final.mdl" "$lang/phones.txt" "$lang/phones/silence.csl"; do
  [ -s "$f" ] || err "$f is missing or empty"
done
mkdir -p "$out"
cp "$am/final.nnet" "$out/am.nnet"
cp "$ali/final.mdl" "$out/final.mdl"
cp "$lang/phones/silence.csl" "$out/silence.csl"
awk '$1 ~ /^[PBM](_[BIES])?$/ { printf "%s%s", (n++ ? ":" : ""), $2 } END { if (!n) exit 1; print "" }' \
  "$lang/phones.txt" > "$out/bilabial.csl" || err "no phone P, B or M in $lang/phones.txt"
printf '%s\n' "# Rest gate: silence where its posterior mass, averaged over 5 frames, is >= 0.5." \
  --silence-threshold=0.5 --window=5 > "$out/silence.conf"
printf '%s\n' "# Closure gate: p, b, m where their posterior mass is >= 0.5, widened by a frame." \
  --silence-threshold=0.5 --window=1 --dilate=1 > "$out/bilabial.conf"
awk '$1 == "PP" { for (i = 2; i <= NF; i++) printf "%s%s", (i > 2 ? "," : ""), $i; print ""; found = 1 }
  END { exit !found }' "$root/conf/visemes_arkit.txt" > "$out/closure_pose.txt" ||
  err "no PP line in $root/conf/visemes_arkit.txt"
