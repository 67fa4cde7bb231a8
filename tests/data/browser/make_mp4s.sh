# tests/data/browser/make_mp4s.sh: sourced by the A/B test cases.
#   make_mp4s DIR PATTERN UTT...   writes DIR/<utt>.mp4 for each UTT: 0.5 s of
#                                  ffmpeg's PATTERN (testsrc, smptebars, ...)
#                                  at 64 x 48, 30 fps, H.264, with a 440 Hz
#                                  AAC tone (one encode, copied: every
#                                  utterance of DIR has the same bytes)
make_mp4s() {
  local dir="$1" pattern="$2" first="$3" u
  shift 2
  mkdir -p "$dir"
  # One encode; the other utterances are copies of it.
  ffmpeg -nostdin -v error -f lavfi -i "$pattern=size=64x48:rate=30" \
    -f lavfi -i sine=frequency=440:duration=0.5 -t 0.5 -pix_fmt yuv420p \
    -c:v libx264 -c:a aac -shortest -fflags +bitexact -map_metadata -1 "$dir/$first.mp4"
  for u in "$@"; do [ "$u" = "$first" ] || cp "$dir/$first.mp4" "$dir/$u.mp4"; done
}
