#!/usr/bin/env bash
# local/synth_speaker.sh: speaks one speaker's utterances of a corpus plan
# (see local/make_plan.pl) and writes 16 kHz (and optionally 48 kHz) wavs and
# engine phone timings ("<utt> <end> <phone> <start> ...", seconds).
set -euo pipefail
noise=false
reverb=false
audio_48k=false
usage="Usage: local/synth_speaker.sh [options] <plan-dir> <speaker-or-line> <wav-dir> <timings-out>
Options:
  --noise true      add white noise at the utterance's SNR (plan column 5)
  --reverb true     add room reverberation (sox reverb; the length stays)
  --audio-48k true  also write <wav-dir>/48k/<utt>.wav
e.g.: local/synth_speaker.sh exp/plan fl-slt corpus/wav exp/timings/fl-slt.txt"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
plan="$1"; spk="$2"; wavdir="$3"; out="$4"
err() { echo "synth_speaker.sh: $*" >&2; exit 1; }
# A number is a line of speakers.txt (so that run.pl's JOB can name one).
read -r name engine voice _ _ _ _ < <(awk -v s="$spk" '$1 == s || NR "" == s' "$plan/speakers.txt") ||
  err "speaker $spk is not in $plan/speakers.txt"
spk="$name"
mkdir -p "$wavdir/16k" "$(dirname "$out")"
if "$audio_48k"; then mkdir -p "$wavdir/48k"; fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
awk -v s="$spk" '$2 == s' "$plan/utts.txt" > "$tmp/utts"
[ -s "$tmp/utts" ] || err "speaker $spk has no utterances in $plan/utts.txt"

# The engines get lowercase text: in capitals they spell some words out.
if [ "$engine" = espeak ]; then
  awk '{ printf "%s %s %s", $1, $3, $4; for (i = 6; i <= NF; i++) printf " %s", tolower($i); print "" }' "$tmp/utts" |
    espeak-synth --voice="$voice" - "$tmp" > "$tmp/events"
  awk '{ printf "%s %.5f", $1, $2 / $3; for (i = 4; i < NF; i += 2) printf " %s %.5f", $i, $(i + 1) / $3; print "" }' \
    "$tmp/events" > "$tmp/timings"
else
  : > "$tmp/timings"
  while read -r utt _ rate pitch _ words; do
    text="$(printf '%s' "$words" | tr 'A-Z' 'a-z')"
    flite -voice "$voice" --setf duration_stretch="$rate" --setf int_f0_target_mean="$pitch" \
      -t "$text" -psdur -o "$tmp/$utt.wav" > "$tmp/ps" || err "flite failed on $utt"
    # -psdur prints "phone:end-time" pairs; each phone starts where the one
    # before ended. The diphone voice (kal16) stops its audio halfway through
    # the final pause, so the last phone ends where the audio does.
    tr ' ' '\n' < "$tmp/ps" | awk -v u="$utt" -v len="$(soxi -D "$tmp/$utt.wav")" -F: 'NF == 2 { ph[++n] = $1; e[n] = $2 }
      END { end = (e[n] > len) ? len : e[n]; printf "%s %s", u, end
            s = 0; for (i = 1; i <= n; i++) { printf " %s %s", ph[i], s; s = e[i] } print "" }' >> "$tmp/timings"
  done < "$tmp/utts"
fi

# Room and noise, then 16 kHz (and 48 kHz). sox -R makes the noise repeatable.
while read -r utt _ _ _ snr _; do
  if [ "$engine" = espeak ]; then src=(-t raw -r 22050 -e signed -b 16 -c 1 "$tmp/$utt.raw")
  else src=("$tmp/$utt.wav"); fi
  [ -f "${src[-1]}" ] || err "no audio was made for $utt"
  if "$reverb" || "$noise"; then
    in="$tmp/$utt.dry.wav"
    # sox's reverb keeps the input length (the tail past the end is cut).
    if "$reverb"; then sox -R "${src[@]}" "$in" reverb 40 50 60; else sox "${src[@]}" "$in"; fi
    if "$noise"; then
      rms="$(sox "$in" -n stat 2>&1 | awk '/^RMS +amplitude/ { print $3 }')"
      # uniform white noise of amplitude v has RMS v / sqrt(3)
      vol="$(awk -v r="$rms" -v s="$snr" 'BEGIN { printf "%.6f", r * sqrt(3) / 10 ^ (s / 20) }')"
      sox -R -n -r "$(soxi -r "$in")" -b 16 -c 1 "$tmp/n.wav" synth "$(soxi -s "$in")s" whitenoise vol "$vol"
      sox -R -m -v 1 "$in" -v 1 "$tmp/n.wav" "$tmp/m.wav"; mv "$tmp/m.wav" "$in"
    fi
    src=("$in")
  fi
  sox -R "${src[@]}" -r 16000 -b 16 -c 1 "$wavdir/16k/$utt.wav" rate -v
  if "$audio_48k"; then sox -R "${src[@]}" -r 48000 -b 16 -c 1 "$wavdir/48k/$utt.wav" rate -v; fi
done < "$tmp/utts"
cp "$tmp/timings" "$out"
echo "synth_speaker.sh: $spk ($engine $voice): $(wc -l < "$tmp/utts") utterances" >&2
