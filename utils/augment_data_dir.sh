#!/usr/bin/env bash
# utils/augment_data_dir.sh: a data directory of acoustically degraded copies
# of another one's utterances, for training models that must work on real
# recordings: each copy's wav.scp entry is a sox pipe (nothing is written to
# disk) applying a random chain of
#   - a level change (peak normalised to -30..-1 dBFS), always;
#   - additive noise (white, pink or brown) at 5..30 dB SNR, with probability
#     --noise-prob;
#   - room reverberation (sox reverb, reverberance 20..80, room 30..100%),
#     with probability --reverb-prob;
#   - a telephone channel (300-3400 Hz band, 8 kHz sampling, back to
#     16 kHz), with probability --telephone-prob.
# The length of every copy equals its source's, so frame-level targets
# (alignments, BSC labels) carry over by key: copy N of <utt> is
# <utt>-aug<N>, same speaker, and <dst>/utt2orig maps it back (see
# utils/map_table_keys.sh).  text, utt2spk, spk2utt, utt2dur, spk2gender and
# phones.ctm are carried over with the new keys; --keep-original true keeps
# the source utterances too (one training set of clean and degraded speech
# whose copies stay with their speaker).  Deterministic for a --seed.
set -euo pipefail
seed=1
copies=1
noise_prob=0.6
reverb_prob=0.4
telephone_prob=0.3
keep_original=false
usage="Usage: utils/augment_data_dir.sh [options] <src-data-dir> <dst-data-dir>
Options:
  --seed N             random seed (default $seed)
  --copies N           degraded copies per utterance (default $copies)
  --noise-prob P       share of copies with additive noise (default $noise_prob)
  --reverb-prob P      share with reverberation (default $reverb_prob)
  --telephone-prob P   share with a telephone channel (default $telephone_prob)
  --keep-original BOOL also keep the source utterances (default $keep_original)
e.g.: utils/augment_data_dir.sh --seed 3 data/train data/train_degraded"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
src="$1"; dst="$2"
export LC_ALL=C
err() { echo "augment_data_dir.sh: $*" >&2; exit 1; }
for f in wav.scp utt2spk; do [ -s "$src/$f" ] || err "$src/$f is missing or empty"; done
[[ "$copies" =~ ^[1-9][0-9]?$ ]] || err "--copies must be 1..99, got '$copies'"
for p in "$noise_prob" "$reverb_prob" "$telephone_prob"; do
  awk -v p="$p" 'BEGIN { exit !(p ~ /^[0-9.]+$/ && p >= 0 && p <= 1) }' || err "a probability must be in [0, 1], got '$p'"
done
command -v sox > /dev/null || err "sox not found (Debian package sox)"
[ "$(cd "$src" && pwd)" != "$(mkdir -p "$dst" && cd "$dst" && pwd)" ] || err "<dst-data-dir> must differ from <src-data-dir>"
# The sources must be files: the noise level is set from each one's RMS.
awk 'NF != 2 { bad = $1; exit } END { if (bad != "") { print bad; exit 1 } }' "$src/wav.scp" > /dev/null ||
  err "$src/wav.scp has an entry that is not '<utt> <file>' (pipes and segments are not supported)"
# RMS of unit-amplitude noise of each colour (sox synth), measured once.
declare -A unit_rms
for c in white pink brown; do
  unit_rms[$c]="$(sox -R -n -r 16000 -c 1 -b 16 -n synth 160000s ${c}noise stat 2>&1 | awk '/^RMS +amplitude/ { print $3 }')"
done
n=0
while read -r utt wav; do
  [ -f "$wav" ] || err "$wav (utterance $utt in $src/wav.scp) not found"
  info="$(sox "$wav" -n stat 2>&1)" || err "sox cannot read $wav: $info"
  rms="$(echo "$info" | awk '/^RMS +amplitude/ { print $3 }')"
  samples="$(echo "$info" | awk '/^Samples read/ { print $3 }')"
  rate="$(soxi -r "$wav")"
  printf '%s %s %s %s %s\n' "$utt" "$wav" "$rms" "$samples" "$rate"
  n=$((n + 1))
done < "$src/wav.scp" > "$dst/.src_info"
awk -v seed="$seed" -v copies="$copies" -v pn="$noise_prob" -v pr="$reverb_prob" -v pt="$telephone_prob" \
    -v uw="${unit_rms[white]}" -v up="${unit_rms[pink]}" -v ub="${unit_rms[brown]}" -v dst="$dst" '
  BEGIN { srand(seed); unit["white"] = uw; unit["pink"] = up; unit["brown"] = ub; split("white pink brown", colour) }
  {
    utt = $1; wav = $2; rms = $3; samples = $4; rate = $5
    for (c = 1; c <= copies; c++) {
      id = utt "-aug" c
      chain = ""; desc = ""
      if (rand() < pr) {
        chain = chain sprintf(" reverb %d 50 %d", 20 + int(60 * rand()), 30 + int(70 * rand())); desc = desc " reverb"
      }
      if (rand() < pt) { chain = chain " sinc 300-3400 rate 8000 rate " rate; desc = desc " telephone" }
      level = -30 + 29 * rand()
      chain = chain sprintf(" gain -n %.1f", level)
      # sox -R: repeatable dither, so a copy decodes the same every time.
      cmd = "sox -R " wav " -t wav -" chain
      if (rand() < pn && rms > 0) {
        col = colour[1 + int(3 * rand())]; snr = 5 + 25 * rand(); off = int(rate * rand())
        # The noise goes in before the level change: its SNR is to the source.
        vol = rms / (unit[col] * 10 ^ (snr / 20))
        cmd = sprintf("sox -R -m -v 1 %s -v %.6g \"|sox -R -n -r %d -c 1 -b 16 -t wav - synth %ds %snoise trim %ds\" -t wav -%s",
                      wav, vol, rate, samples + off, col, off, chain)
        desc = desc sprintf(" %s-noise-%.0fdB", col, snr)
      }
      printf "%s %s |\n", id, cmd > (dst "/wav.scp")
      printf "%s %s\n", id, utt > (dst "/utt2orig")
      printf "%s level%.0fdBFS%s\n", id, level, desc > (dst "/utt2augment")
    }
  }' "$dst/.src_info"
rm -f "$dst/.src_info"
# Carry the per-utterance files over to the new keys (utils/map_table_keys.sh),
# speaker files as they are.
for f in text utt2spk utt2dur phones.ctm; do
  if [ -f "$src/$f" ]; then
    "$here/map_table_keys.sh" --keep-original "$keep_original" "$dst/utt2orig" < "$src/$f" > "$dst/$f"
  fi
done
if [ "$keep_original" = true ]; then cat "$src/wav.scp" >> "$dst/wav.scp"; fi
sort -o "$dst/wav.scp" "$dst/wav.scp"; sort -o "$dst/utt2orig" "$dst/utt2orig"; sort -o "$dst/utt2augment" "$dst/utt2augment"
[ -f "$src/spk2gender" ] && cp "$src/spk2gender" "$dst/"
awk '{ u[$2] = u[$2] " " $1 } END { for (s in u) print s u[s] }' "$dst/utt2spk" | sort > "$dst/spk2utt"
echo "augment_data_dir.sh: $dst: $((n * copies)) degraded copies of $n utterances of $src$([ "$keep_original" = true ] && echo " and the originals")" \
  "($(grep -c noise "$dst/utt2augment" || true) with noise, $(grep -c reverb "$dst/utt2augment" || true) reverberant," \
  "$(grep -c telephone "$dst/utt2augment" || true) telephone band)" >&2
