#!/usr/bin/env bash
# local/synth_speaker.sh: speaks the utterances of one or more speakers of a
# corpus plan (see local/make_plan.pl) and writes 16 kHz (and optionally
# 48 kHz) wavs, engine phone timings ("<utt> <end> <phone> <start> ...",
# seconds) and the 16 kHz durations ("<utt> <seconds>", as utt2dur).
# The synthesizers (espeak-synth, flite-synth) speak whole lists in one
# process and write the wavs and timings themselves; only --noise and
# --reverb add sox runs per utterance.
set -euo pipefail
noise=false
reverb=false
audio_48k=false
durations_out=""
usage="Usage: local/synth_speaker.sh [options] <plan-dir> <speakers> <wav-dir> <timings-out>
<speakers> is a speaker, a line number of <plan-dir>/speakers.txt, or a file
listing speakers (or line numbers), one a line.
Options:
  --noise true           add white noise at the utterance's SNR (plan column 5)
  --reverb true          add room reverberation (sox reverb; the length stays)
  --audio-48k true       also write <wav-dir>/48k/<utt>.wav
  --durations-out FILE   write '<utt> <seconds>' of the 16 kHz audio to FILE
e.g.: local/synth_speaker.sh exp/plan fl-slt corpus/wav exp/timings/fl-slt.txt"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
plan="$1"; spk_arg="$2"; wavdir="$3"; out="$4"
err() { echo "synth_speaker.sh: $*" >&2; exit 1; }
mkdir -p "$wavdir/16k" "$(dirname "$out")"
if "$audio_48k"; then mkdir -p "$wavdir/48k"; fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
if [ -f "$spk_arg" ]; then cp "$spk_arg" "$tmp/want"; else printf '%s\n' "$spk_arg" > "$tmp/want"; fi
# One pass over the plan: the speakers (a number is a line of speakers.txt,
# so that run.pl's JOB can name one) and one text list per engine,
# "<utt> <voice> <rate> <pitch> <text>", for one synthesizer process per
# engine. flite starts every utterance afresh; espeak-ng carries state from
# one utterance to the next, so espeak-synth speaks each voice in a fresh
# copy of its initialized engine (--fresh-voice, its default): a speaker's
# audio depends on its own utterances only, not on the other speakers of its
# job. The engines get lowercase text: in capitals they spell some words out.
awk -v tmp="$tmp" 'FILENAME == ARGV[1] { want[$1] = 1; next }
  FILENAME == ARGV[2] { k = ($1 in want) ? $1 : FNR ""
    if (k in want) { found[k] = 1; engine[$1] = $2; voice[$1] = $3
      if ($2 != "espeak" && $2 != "flite") { print "speaker " $1 ": unknown engine " $2; bad = 1; exit }
      if ($2 == "espeak" && !es++) print "espeak-synth espeak.lines 22050" > (tmp "/lists")
      else if ($2 == "flite" && !fl++) print "flite-synth flite.lines 16000" > (tmp "/lists") } next }
  $2 in engine { f = tmp "/" engine[$2] ".lines"; n[$2]++
    printf "%s %s %s %s", $1, voice[$2], $3, $4 > f
    for (i = 6; i <= NF; i++) printf " %s", tolower($i) > f
    print "" > f; print $1, $5, (engine[$2] == "espeak" ? 22050 : 16000) > (tmp "/snr") }
  END { if (bad) exit 1
        for (k in want) if (!(k in found)) { print "speaker " k " is not in " ARGV[2]; exit 1 }
        for (s in engine) if (!(s in n)) { print "speaker " s " has no utterances in " ARGV[3]; exit 1 } }' \
  "$tmp/want" "$plan/speakers.txt" "$plan/utts.txt" > "$tmp/missing" || err "$(cat "$tmp/missing")"

: > "$tmp/events"
: > "$tmp/durations"
while read -r synth list own_rate; do
  if ! "$noise" && ! "$reverb"; then
    # Dry speech goes straight to its final rates, both from one synthesis.
    if "$audio_48k"; then
      "$synth" --voice-per-line --sample-rate=16000 --sample-rate-2=48000 "$tmp/$list" \
        "$wavdir/16k" "$wavdir/48k" >> "$tmp/events" || err "$synth failed on $list"
    else
      "$synth" --voice-per-line --sample-rate=16000 "$tmp/$list" "$wavdir/16k" >> "$tmp/events" ||
        err "$synth failed on $list"
    fi
  else
    # Room and noise work on the synthesizer's own rate, then 16 kHz (and
    # 48 kHz).
    "$synth" --voice-per-line --sample-rate="$own_rate" "$tmp/$list" "$tmp" >> "$tmp/events" ||
      err "$synth failed on $list"
  fi
done < "$tmp/lists"
if "$noise" || "$reverb"; then
  # sox -R makes the noise repeatable.
  while read -r utt snr own_rate; do
    in="$tmp/$utt.wav"
    [ -f "$in" ] || err "no audio was made for $utt"
    if "$reverb"; then
      # sox's reverb keeps the input length (the tail past the end is cut).
      sox -R "$in" "$tmp/r.wav" reverb 40 50 60; mv "$tmp/r.wav" "$in"
    fi
    if "$noise"; then
      rms="$(sox "$in" -n stat 2>&1 | awk '/^RMS +amplitude/ { print $3 }')"
      # uniform white noise of amplitude v has RMS v / sqrt(3)
      vol="$(awk -v r="$rms" -v s="$snr" 'BEGIN { printf "%.6f", r * sqrt(3) / 10 ^ (s / 20) }')"
      sox -R -n -r "$own_rate" -b 16 -c 1 "$tmp/n.wav" synth "$(soxi -s "$in")s" whitenoise vol "$vol"
      sox -R -m -v 1 "$in" -v 1 "$tmp/n.wav" "$tmp/m.wav"; mv "$tmp/m.wav" "$in"
    fi
    if "$audio_48k"; then sox -R "$in" -r 48000 -b 16 -c 1 "$wavdir/48k/$utt.wav" rate -v; fi
    if [ "$own_rate" = 16000 ]; then mv "$in" "$wavdir/16k/$utt.wav"
    else sox -R "$in" -r 16000 -b 16 -c 1 "$wavdir/16k/$utt.wav" rate -v; fi
    printf '%s %s\n' "$utt" "$(soxi -D "$wavdir/16k/$utt.wav")" >> "$tmp/durations"
  done < "$tmp/snr"
fi
echo "synth_speaker.sh: $(tr '\n' ' ' < "$tmp/speakers")" >&2

# Synthesizer lines "<utt> <num-samples> <rate> (<phone> <start-sample>)..."
# to seconds. The 16 kHz length of dry speech is what libsoxr gives,
# round(n * 16000 / rate) samples; with noise or reverb soxi measured it.
awk -v dry="$( ! "$noise" && ! "$reverb" && echo 1)" -v durs="$tmp/durations" '{
    printf "%s %.5f", $1, $2 / $3; for (i = 4; i < NF; i += 2) printf " %s %.5f", $i, $(i + 1) / $3; print ""
    if (dry) printf "%s %.6f\n", $1, int($2 * 16000 / $3 + 0.5) / 16000 >> durs }' "$tmp/events" > "$tmp/timings"
cp "$tmp/timings" "$out"
if [ -n "$durations_out" ]; then cp "$tmp/durations" "$durations_out"; fi
