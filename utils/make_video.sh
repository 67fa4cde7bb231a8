#!/usr/bin/env bash
# utils/make_video.sh: renders one utterance's blendshape curves on a face
# model with bsc-render and muxes the frames with its audio into an mp4
# (H.264 yuv420p video, AAC audio) to watch them together.
set -euo pipefail
fps=60
width=320
height=320
views=front,three-quarter
compare=
crf=18
audio_bitrate=128k
usage="Usage: make_video.sh [options] <model> <bsc-rspecifier> <utt-id> <audio-file> <out.mp4>
Renders utterance <utt-id> of a BSC archive (one column per model shape, in
the model's order, as bsc-render reads it) on <model>, and muxes the frames
with <audio-file> (any format sox reads; converted to WAV first) into an
H.264 (yuv420p) + AAC mp4.  Video and audio are cut to the shorter of the
two.  The frame is (views x archives x width) by height pixels.
Options (default):
  --fps FPS             frame rate of the curves and the video ($fps)
  --width PX --height PX  size of each view, even numbers ($width x $height)
  --views LIST          bsc-render views: front, three-quarter, profile ($views)
  --compare RSPECIFIER  second archive, rendered to the right ()
  --crf N               x264 quality, lower is better ($crf)
  --audio-bitrate RATE  AAC bit rate ($audio_bitrate)
e.g.: make_video.sh --width 160 --height 160 models/generic/generic.mdl ark:tests/data/bsc/ref51.txt utt1 tests/data/wav/espeak_01.wav /tmp/utt1.mp4"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/parse_options.sh"
if [ $# -ne 5 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
model="$1"; rspec="$2"; utt="$3"; audio="$4"; mp4="$5"
err() { echo "make_video.sh: $*" >&2; exit 1; }
for c in ffmpeg sox soxi; do
  command -v "$c" > /dev/null || err "$c not found (Debian packages ffmpeg and sox)"
done
for p in bsc-render copy-matrix; do
  if ! command -v "$p" > /dev/null; then
    [ -x "$here/../bin/$p" ] || err "$p not found (build lipkit, or put bin/ on PATH)"
    PATH="$here/../bin:$PATH"
  fi
done
[[ "$fps" =~ ^[0-9]+([.][0-9]+)?$ ]] && awk -v f="$fps" 'BEGIN { exit !(f > 0) }' ||
  err "--fps must be a positive number, got '$fps'"
for v in "$width" "$height"; do
  [[ "$v" =~ ^[0-9]+$ ]] && [ "$v" -ge 16 ] && [ $((v % 2)) -eq 0 ] ||
    err "--width and --height must be even numbers >= 16 (H.264 4:2:0), got '$v'"
done
[ -e "$model" ] || err "model '$model' not found"
[ -f "$audio" ] || err "audio file '$audio' not found"
[ -d "$(dirname "$mp4")" ] || err "output directory '$(dirname "$mp4")' does not exist"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The one utterance, as a text archive (bsc-render reads every key it is
# given); awk reads to the end so that copy-matrix sees no broken pipe.
copy-matrix --print-args=false "$rspec" ark,t:- 2> "$tmp/copy.log" |
  awk -v u="$utt" '$1 == u && $2 == "[" && !done { on = 1 } on { print } on && /\]/ { on = 0; done = 1 }' \
    > "$tmp/utt.txt" ||
  { cat "$tmp/copy.log" >&2; err "cannot read $rspec"; }
[ -s "$tmp/utt.txt" ] || { cat "$tmp/copy.log" >&2; err "utterance '$utt' is not in $rspec"; }
render_opts=(--width="$width" --height="$height" --views="$views")
[ -z "$compare" ] || render_opts+=(--compare="$compare")
bsc-render --print-args=false "${render_opts[@]}" "$model" ark:"$tmp/utt.txt" "$tmp/frames" \
  2> "$tmp/render.log" || { cat "$tmp/render.log" >&2; err "bsc-render failed"; }
num_frames=$(find "$tmp/frames/$utt" -name '*.png' | wc -l)
[ "$num_frames" -gt 0 ] || err "bsc-render wrote no frames for '$utt'"

# The audio as WAV (sox reads what ffmpeg may not), cut to the curves' length.
sox "$audio" "$tmp/audio.wav" 2> "$tmp/sox.log" || { cat "$tmp/sox.log" >&2; err "sox cannot read '$audio'"; }
audio_s=$(soxi -D "$tmp/audio.wav")
video_s=$(awk -v n="$num_frames" -v f="$fps" 'BEGIN { printf "%.6f", n / f }')
dur=$(awk -v a="$audio_s" -v v="$video_s" 'BEGIN { printf "%.6f", (a < v) ? a : v }')
frames=$(awk -v d="$dur" -v f="$fps" 'BEGIN { n = int(d * f + 0.5); print (n < 1) ? 1 : n }')
sox "$tmp/audio.wav" "$tmp/cut.wav" trim 0 "$dur"

ffmpeg -nostdin -hide_banner -loglevel error -y \
  -framerate "$fps" -t "$(awk -v n="$frames" -v f="$fps" 'BEGIN { printf "%.6f", n / f }')" \
  -i "$tmp/frames/$utt/%06d.png" -i "$tmp/cut.wav" -map 0:v:0 -map 1:a:0 \
  -c:v libx264 -crf "$crf" -pix_fmt yuv420p -r "$fps" \
  -c:a aac -b:a "$audio_bitrate" -movflags +faststart "$mp4" ||
  err "ffmpeg failed"
echo "make_video.sh: wrote $mp4 ($frames frames at $fps fps, ${dur} s; audio ${audio_s} s)" >&2
