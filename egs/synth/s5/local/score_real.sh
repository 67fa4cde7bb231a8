#!/usr/bin/env bash
# local/score_real.sh: how the face behaves on real recordings that have no
# truth: for each clip animated by local/animate.sh, the share of pause
# frames with closed lips (pauses: unvoiced runs of at least --min-pause in
# the clip's energy VAD, <utt>.vad.ark) and the share of speech frames with
# the lips apart, for the network's raw output, after post-processing, and
# after post-processing with the rest gate (bsc-postprocess
# --vad-rspecifier).  The 'gate' row is measured with the same VAD that
# drives it, so its pause figure shows that the gate works, not that the
# model knows silence; 'gate_am' (where animate.sh wrote <utt>.amvad.ark
# and <utt>.bilabial.ark) rests the face where the acoustic model hears
# silence and closes the lips where it hears p, b, m, decisions made
# without the energy VAD that finds the pauses scored; raw and pp are the
# regressor's own.
set -euo pipefail
face=""
postprocess_config=""
min_pause=0.15
open_mm=3
usage="Usage: local/score_real.sh [options] <regressor-dir> <out-tsv> <animate-dir>...
Each <animate-dir> is local/animate.sh's output (<utt>.raw.ark, <utt>.vad.ark).
Writes <out-tsv> (one row per clip and system, and the pooled rows 'all')
and prints it as a table.
Options:
  --face MODEL            face model (default models/generic/generic.mdl)
  --postprocess-config F  bsc-postprocess options (default <regressor-dir>/postprocess.conf
                          or conf/bsc_postprocess.conf)
  --min-pause S           pauses scored: at least this long (default $min_pause)
  --open-mm MM            lips apart: an opening of at least this (default $open_mm)
e.g.: local/score_real.sh exp/regress_am exp/animate/real.tsv exp/animate/*/"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -lt 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
reg="$1"; tsv="$2"; shift 2
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "score_real.sh: $*" >&2; exit 1; }
[ -n "$face" ] || face="$root/models/generic/generic.mdl"
if [ -z "$postprocess_config" ]; then
  postprocess_config="$root/conf/bsc_postprocess.conf"
  [ -s "$reg/postprocess.conf" ] && postprocess_config="$reg/postprocess.conf"
fi
names="$reg/target_names.txt"
[ -s "$names" ] || err "$names is missing"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
score() {  # <key> <system> <bsc-rspecifier> <vad-rspecifier>: one row of $tsv
  # The prediction is its own reference: only the "pred" figures count.
  bsc-eval-lips --names="$names" --open-mm="$open_mm" --min-pause="$min_pause" \
    --vad-rspecifier="$4" "$face" "$3" "$3" > "$tmp/lips" 2> "$tmp/log" ||
    err "bsc-eval-lips failed on $1 ($2): $(tail -2 "$tmp/log")"
  awk -v k="$1" -v s="$2" '{ v[$1] = $2 }
    END { printf "%s\t%s\t%s\t%s\t%d\t%d\n", k, s, v["pause-closure-pred"], v["speech-opening-pred"], v["pause-frames"], v["speech-frames"] }' \
    "$tmp/lips" >> "$tsv"
}
all_am=true
printf 'clip\tsystem\tpause_closed\tspeech_open\tpause_frames\tspeech_frames\n' > "$tsv"
for d in "$@"; do
  d="${d%/}"; u="$(basename "$d")"
  for f in "$d/$u.raw.ark" "$d/$u.vad.ark"; do [ -s "$f" ] || err "$f is missing (run local/animate.sh)"; done
  cp "$d/$u.raw.ark" "$tmp/$u.raw.ark"
  bsc-postprocess --config="$postprocess_config" --names="$names" ark:"$d/$u.raw.ark" ark:"$tmp/$u.pp.ark" \
    2> "$tmp/log" || err "bsc-postprocess failed on $u: $(tail -2 "$tmp/log")"
  bsc-postprocess --config="$postprocess_config" --names="$names" --vad-rspecifier=ark:"$d/$u.vad.ark" \
    ark:"$d/$u.raw.ark" ark:"$tmp/$u.gate.ark" 2> "$tmp/log" ||
    err "bsc-postprocess --vad-rspecifier failed on $u: $(tail -2 "$tmp/log")"
  systems="raw pp gate"
  if [ -s "$d/$u.amvad.ark" ] && [ -s "$d/$u.bilabial.ark" ] && [ -s "$reg/vad/closure_pose.txt" ]; then
    # The acoustic model's gates (as animate.sh applies them): scored on the
    # energy VAD's pauses, which they did not see.
    bsc-postprocess --config="$postprocess_config" --names="$names" --vad-rspecifier=ark:"$d/$u.amvad.ark" \
      --closure-rspecifier=ark:"$d/$u.bilabial.ark" --closure-pose="$(cat "$reg/vad/closure_pose.txt")" \
      ark:"$d/$u.raw.ark" ark:"$tmp/$u.gate_am.ark" 2> "$tmp/log" ||
      err "bsc-postprocess with the AM's voice activity failed on $u: $(tail -2 "$tmp/log")"
    systems="$systems gate_am"
  else
    all_am=false
  fi
  cat "$d/$u.vad.ark" >> "$tmp/vad.ark"
  for sys in $systems; do
    score "$u" "$sys" ark:"$tmp/$u.$sys.ark" ark:"$d/$u.vad.ark"
    cat "$tmp/$u.$sys.ark" >> "$tmp/all.$sys.ark"
  done
done
all_systems="raw pp gate"
$all_am && all_systems="$all_systems gate_am"
for sys in $all_systems; do score all "$sys" ark:"$tmp/all.$sys.ark" ark:"$tmp/vad.ark"; done
echo "| clip | system | closed in pauses | open in speech | pause frames | speech frames |"
echo "|---|---|---|---|---|---|"
awk -F'\t' 'NR > 1 { printf "| %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6 }' "$tsv"
