#!/usr/bin/env bash
# Summarises an mp4 with ffprobe for the make_video.sh tests:
#   probe-mp4.sh <file.mp4> <fps> <expected-seconds>
# prints one line per stream (type, codec, pixel format, size, frame rate)
# and fails unless there is exactly one video and one audio stream whose
# durations agree with each other and with <expected-seconds> within one
# frame (1 / <fps>).
set -euo pipefail
mp4=$1 fps=$2 want=$3
ffprobe -v error -show_entries stream=codec_type,codec_name,pix_fmt,width,height,r_frame_rate,duration \
  -of csv=p=0:nk=0 "$mp4" > "$mp4.probe"
awk -F, -v fps="$fps" -v want="$want" '
  function abs(x) { return x < 0 ? -x : x }
  { delete f; for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] } }
  f["codec_type"] == "video" { nv++; vd = f["duration"]
    print "video " f["codec_name"] " " f["pix_fmt"] " " f["width"] "x" f["height"] " " f["r_frame_rate"] }
  f["codec_type"] == "audio" { na++; ad = f["duration"]; print "audio " f["codec_name"] }
  END {
    if (nv != 1 || na != 1) { print "expected one video and one audio stream, got " nv + 0 " and " na + 0; exit 1 }
    if (abs(vd - ad) > 1 / fps + 1e-6) { print "video " vd " s and audio " ad " s differ by more than a frame"; exit 1 }
    if (abs(vd - want) > 1 / fps + 1e-6) { print "video lasts " vd " s, expected " want; exit 1 }
  }' "$mp4.probe"
