#!/usr/bin/env bash
# local/animate.sh: lip animation for a voice track, as a pipe of lipkit
# programs: compute-lmfb (60 fps, the video frames) | nnet-forward (the BSC
# regressor) | bsc-postprocess (median, bias removal, scaling: the paper's
# section 4.2), then the curves as Live Link Face CSV, JSON and glTF (.glb),
# a plot, and an mp4 of the rendered face with the audio.
set -euo pipefail
face=""
render=true
width=320
height=320
postprocess_config=""
fbank_config=""
rest_gate=auto
closure_gate=true
utt=""
usage="Usage: local/animate.sh [options] <regressor-dir> <audio-file> <out-dir>
<regressor-dir> holds final.nnet (nnet-regress output: filterbanks to BSCs)
and target_names.txt (its output columns, e.g. conf/bsc_names_speech32.txt).
<audio-file> is anything sox reads (wav, flac, ogg, raw with options...), any
rate, mono or not: it is converted to 16 kHz mono first.  Writes to <out-dir>:
  <utt>.raw.ark / <utt>.bsc.ark  network output / post-processed BSCs (Kaldi)
  <utt>.vad.ark  voice activity at 60 fps (compute-mfcc | compute-vad)
  <utt>.amvad.ark  voice activity from the acoustic model's silence, and
  <utt>.bilabial.ark  where it hears p, b, m (with <regressor-dir>/vad/ as
               local/make_vad_dir.sh writes it; local/am_gates.sh)
  <utt>.csv    Live Link Face CSV (Unreal, Blender and Maya importers)
  <utt>.json   names, frame rate and frames
  visemes/<utt>.{csv,json}  the 15 Oculus viseme weights per frame (bsc-to-visemes)
  mouth/<utt>.{tsv,json,xml}  Rhubarb Lip Sync mouth shapes A-H, X (bsc-to-mouth-shapes)
  <utt>.glb    glTF 2.0: the face with its blendshapes and the animation
  <utt>.png    jawOpen, mouthClose, mouthPucker, mouthFunnel over time
  <utt>.mp4    the rendered face (front and three-quarter) with the audio
Options:
  --face MODEL            face model for .glb and .mp4 (default models/generic/generic.mdl)
  --utt ID                utterance id (default: the audio file's name without extension)
  --render BOOL           make the .mp4 (default $render)
  --width W --height H    size of each rendered view (default ${width}x${height})
  --postprocess-config F  bsc-postprocess options (default: <regressor-dir>/postprocess.conf
                          if there is one, as run.sh tunes it, else conf/bsc_postprocess.conf)
  --fbank-config F        compute-lmfb options (default: <regressor-dir>/fbank.conf)
  --rest-gate WHICH       bring the face to rest in the pauses of a voice activity
                          decision (bsc-postprocess --vad-rspecifier): am (the acoustic
                          model's silence), energy (compute-vad), none, or auto: am
                          if <regressor-dir>/vad/ has the model, else none (default $rest_gate)
  --closure-gate BOOL     with the AM's gates, also close the lips where the AM hears
                          p, b, m (bsc-postprocess --closure-rspecifier; default $closure_gate)
e.g.: local/animate.sh exp/regress_am /usr/share/asterisk/sounds/en_US_f_Allison/hello-world.wav exp/animate/hello"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
dir="$1"; audio="$2"; out="$3"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "animate.sh: $*" >&2; exit 1; }
have_am_vad=false
[ -s "$dir/vad/am.nnet" ] && [ -s "$dir/vad/bilabial.conf" ] && [ -s "$dir/vad/closure_pose.txt" ] && have_am_vad=true
case "$rest_gate" in
  auto) if $have_am_vad; then rest_gate=am; else rest_gate=none; fi ;;
  true) rest_gate=energy ;;   # the earlier boolean form
  false) rest_gate=none ;;
  am) $have_am_vad || err "--rest-gate am needs $dir/vad/ (am.nnet, final.mdl, silence and bilabial phones: local/make_vad_dir.sh)" ;;
  energy|none) ;;
  *) err "--rest-gate must be auto, am, energy or none, got '$rest_gate'" ;;
esac
[ -n "$face" ] || face="$root/models/generic/generic.mdl"
if [ -z "$postprocess_config" ]; then
  postprocess_config="$root/conf/bsc_postprocess.conf"
  [ -s "$dir/postprocess.conf" ] && postprocess_config="$dir/postprocess.conf"
fi
[ -n "$fbank_config" ] || fbank_config="$dir/fbank.conf"
for f in "$dir/final.nnet" "$dir/target_names.txt" "$fbank_config" "$postprocess_config"; do
  [ -s "$f" ] || err "$f is missing or empty"
done
[ -d "$audio" ] && err "$audio is a directory; give an audio file"
[ -e "$audio" ] || err "audio file $audio not found"
[ -r "$audio" ] || err "audio file $audio cannot be read"
command -v sox > /dev/null || err "sox not found (Debian package sox)"
for b in compute-lmfb nnet-forward bsc-postprocess bsc-export bsc-map-names bsc-to-visemes bsc-to-mouth-shapes; do
  command -v "$b" > /dev/null || err "$b not on PATH (build lipkit with make, then . ./path.sh)"
done
if [ -z "$utt" ]; then utt="$(basename "$audio")"; utt="${utt%.*}"; fi
[[ "$utt" =~ ^[^[:space:]]+$ ]] || err "the utterance id '$utt' must be one token (use --utt)"
mkdir -p "$out/log"
names="$dir/target_names.txt"
names51="$root/conf/bsc_names_51.txt"
wav="$out/$utt.16k.wav"
sox -R "$audio" -r 16000 -c 1 -b 16 -e signed-integer "$wav" 2> "$out/log/sox.log" ||
  err "sox could not read $audio (see $out/log/sox.log)"
dur="$(soxi -D "$wav")"
awk -v d="$dur" 'BEGIN { exit !(d > 0.1) }' || err "$audio is empty or shorter than 0.1 s (${dur} s)"

echo "animate.sh: $audio ($dur s) -> $out/$utt.*; rest gate: $rest_gate$([ "$rest_gate" = am ] && $closure_gate && echo ", closure gate: am"); logs in $out/log" >&2
echo "$utt $wav" > "$out/wav.scp"
# The filterbanks once, for the regressor and the AM's gates.
compute-lmfb --config="$fbank_config" scp:"$out/wav.scp" ark:"$out/log/fbank.ark" 2> "$out/log/compute-lmfb.log" ||
  err "feature extraction failed (see $out/log/compute-lmfb.log)"
nnet-forward "$dir/final.nnet" ark:"$out/log/fbank.ark" ark:"$out/$utt.raw.ark" 2> "$out/log/nnet-forward.log" ||
  err "the network failed (see $out/log/nnet-forward.log)"
# Voice activity at the BSC rate: Kaldi's energy VAD on 60 fps MFCCs (the
# same framing as the filterbanks, so frame t is the same instant).
compute-mfcc --frame-rate=60 --dither=0 scp:"$out/wav.scp" ark:- 2> "$out/log/compute-vad.log" |
  compute-vad ark:- ark:"$out/$utt.vad.ark" 2>> "$out/log/compute-vad.log" ||
  err "voice activity detection failed (see $out/log/compute-vad.log)"
if $have_am_vad; then
  "$here/am_gates.sh" "$dir/vad" ark:"$out/log/fbank.ark" "$out/$utt" 2> "$out/log/am-gates.log" ||
    err "the acoustic model's gates failed (see $out/log/am-gates.log)"
  mv "$out/$utt.gates.log" "$out/log/" 2> /dev/null || true
fi
rm -f "$out/log/fbank.ark"
gate=()
case "$rest_gate" in
  am) gate=(--vad-rspecifier=ark:"$out/$utt.amvad.ark")
      $closure_gate && gate+=(--closure-rspecifier=ark:"$out/$utt.bilabial.ark"
                              --closure-pose="$(cat "$dir/vad/closure_pose.txt")") ;;
  energy) gate=(--vad-rspecifier=ark:"$out/$utt.vad.ark") ;;
esac
bsc-postprocess --config="$postprocess_config" --names="$names" "${gate[@]}" ark:"$out/$utt.raw.ark" \
  ark:"$out/$utt.bsc.ark" 2> "$out/log/bsc-postprocess.log" ||
  err "bsc-postprocess failed (see $out/log/bsc-postprocess.log)"
frames="$(feat-to-len --print-args=false ark:"$out/$utt.bsc.ark" 2> /dev/null)"

echo "$utt $dur" > "$out/utt2dur"
bsc-export --format=livelink --names="$names" ark:"$out/$utt.bsc.ark" "$out" 2> "$out/log/export.log"
bsc-export --format=json --names="$names" ark:"$out/$utt.bsc.ark" "$out" 2>> "$out/log/export.log"
# The same animation as the 15 Oculus visemes (game and VRChat rigs):
# non-negative weights summing to 1 per frame (bsc-to-visemes).
mkdir -p "$out/visemes"
bsc-to-visemes --names="$names" --table="$root/conf/visemes_arkit.txt" \
  --viseme-names-out="$out/visemes/names.txt" ark:"$out/$utt.bsc.ark" ark:"$out/visemes/$utt.ark" \
  2>> "$out/log/export.log" || err "bsc-to-visemes failed (see $out/log/export.log)"
for fmt in csv json; do
  bsc-export --format=$fmt --names="$out/visemes/names.txt" ark:"$out/visemes/$utt.ark" "$out/visemes" \
    2>> "$out/log/export.log" || err "the viseme export failed (see $out/log/export.log)"
done
# ... and as Rhubarb Lip Sync's mouth shapes (2D animation tools).
for fmt in tsv json xml; do
  bsc-to-mouth-shapes --output-format=$fmt --names="$names" --table="$root/conf/mouth_shapes_arkit.txt" \
    --sound-file="$(basename "$audio")" ark:"$out/$utt.bsc.ark" "$out/mouth" 2>> "$out/log/export.log" ||
    err "bsc-to-mouth-shapes failed (see $out/log/export.log)"
done
# The face model's columns: the predicted shapes, and the rest at rest (0).
bsc-map-names --from-names="$names" --to-names="$names51" ark:"$out/$utt.bsc.ark" \
  ark:"$out/$utt.bsc51.ark" 2>> "$out/log/export.log"
if [ -f "$face" ]; then
  bsc-export --format=gltf --model="$face" --names="$names51" --durations=ark,t:"$out/utt2dur" \
    ark:"$out/$utt.bsc51.ark" "$out" 2>> "$out/log/export.log" ||
    err "glTF export failed (see $out/log/export.log)"
else
  echo "animate.sh: no face model $face (bash models/make-generic-model.sh): no .glb or .mp4" >&2
  render=false
fi
"$here/../utils/plot_bsc.sh" --names "$names" --title "$utt: post-processed BSCs" \
  ark:"$out/$utt.bsc.ark" "$utt" "$out/$utt.png" 2> "$out/log/plot.log" ||
  err "plotting failed (see $out/log/plot.log)"
if $render; then
  "$here/../utils/make_video.sh" --width "$width" --height "$height" "$face" ark:"$out/$utt.bsc51.ark" \
    "$utt" "$wav" "$out/$utt.mp4" 2> "$out/log/video.log" || err "video failed (see $out/log/video.log)"
fi
echo "animate.sh: $frames frames at 60 fps; wrote $out/$utt.{csv,json,png$([ -f "$face" ] && echo ,glb)$($render && echo ,mp4)}" >&2
