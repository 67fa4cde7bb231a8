#!/usr/bin/env bash
# local/am_gates.sh: the acoustic model's two decisions for bsc-postprocess
# (--vad-rspecifier and --closure-rspecifier), from one pass of the AM over
# the features: <out-prefix>.amvad.ark (1 speech, 0 silence) and
# <out-prefix>.bilabial.ark (0 where it hears p, b or m).
set -euo pipefail
usage="Usage: local/am_gates.sh <vad-dir> <feats-rspecifier> <out-prefix>
<vad-dir>: local/make_vad_dir.sh's output.
e.g.: local/am_gates.sh exp/regress_am/vad scp:data/av/test/feats.scp exp/eval/regress_am/am"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
vad="$1"; feats="$2"; out="$3"
err() { echo "am_gates.sh: $*" >&2; exit 1; }
for f in am.nnet final.mdl silence.csl bilabial.csl silence.conf bilabial.conf; do
  [ -s "$vad/$f" ] || err "$vad/$f is missing or empty (local/make_vad_dir.sh)"
done
nnet-forward "$vad/am.nnet" "$feats" ark:"$out.post.ark" 2> "$out.gates.log" ||
  err "the acoustic model failed on $feats (see $out.gates.log)"
compute-vad-from-posteriors --config="$vad/silence.conf" --silence-phones="$(cat "$vad/silence.csl")" \
  "$vad/final.mdl" ark:"$out.post.ark" ark:"$out.amvad.ark" 2>> "$out.gates.log" ||
  err "the silence decision failed (see $out.gates.log)"
compute-vad-from-posteriors --config="$vad/bilabial.conf" --silence-phones="$(cat "$vad/bilabial.csl")" \
  "$vad/final.mdl" ark:"$out.post.ark" ark:"$out.bilabial.ark" 2>> "$out.gates.log" ||
  err "the p, b, m decision failed (see $out.gates.log)"
rm -f "$out.post.ark"
