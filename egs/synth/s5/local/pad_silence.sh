#!/usr/bin/env bash
# local/pad_silence.sh: puts silence before and after every utterance of a
# synthetic corpus, as a recording has it.  The engines' output starts and
# ends on the first and last phone; a model trained on that never sees a
# pause longer than a comma and does not learn to rest the mouth in one.
# Pads each wav of the data directories in place (sox pad) with a random
# lead and tail of --min to --max seconds, lays a quiet room's noise floor
# (pink noise at --floor-db dB below full scale) over the whole utterance,
# as a microphone has it (digital silence would give constant features that
# a flat-start GMM cannot align), and shifts phones.ctm (adding SIL segments
# for the padding), utt2dur and phone_frames.ark to match.
set -euo pipefail
seed=1
min=0.2
max=0.8
floor_db=60
usage="Usage: local/pad_silence.sh [options] <data-dir>...
Each <data-dir> has wav.scp (files), phones.ctm, utt2dur, and a phones.txt
one level up (local/make_corpus.sh's layout).
Options:
  --seed N    random seed (default $seed)
  --min S     shortest lead or tail, seconds (default $min)
  --max S     longest (default $max)
  --floor-db D  noise floor, dB below full scale (default $floor_db)
e.g.: local/pad_silence.sh --seed 1 data/train data/dev data/test"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -lt 1 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
export LC_ALL=C
err() { echo "pad_silence.sh: $*" >&2; exit 1; }
awk -v a="$min" -v b="$max" 'BEGIN { exit !(a >= 0 && b >= a && b <= 30) }' ||
  err "--min and --max must satisfy 0 <= min <= max <= 30, got $min $max"
awk -v d="$floor_db" 'BEGIN { exit !(d >= 20 && d <= 120) }' || err "--floor-db must be in [20, 120], got $floor_db"
n=0
for d in "$@"; do
  for f in wav.scp phones.ctm utt2dur; do [ -s "$d/$f" ] || err "$d/$f is missing or empty"; done
  phones="$d/../phones.txt"
  [ -s "$phones" ] || err "$phones is missing (needed for $d/phone_frames.ark)"
  # One lead and tail per utterance, from the seed and the utterance's
  # place, so a rerun pads the same way.
  awk -v seed="$seed" -v a="$min" -v b="$max" 'BEGIN { srand(seed) }
    { printf "%s %.3f %.3f\n", $1, a + (b - a) * rand(), a + (b - a) * rand() }' "$d/wav.scp" > "$d/utt2pad"
  # wav.scp and utt2pad have the same keys in the same order.
  while read -r utt wav lead tail; do
    [ -f "$wav" ] || err "$wav (utterance $utt of $d/wav.scp) is not a file"
    rate="$(soxi -r "$wav")"
    samples="$(awk -v n="$(soxi -s "$wav")" -v r="$rate" -v a="$lead" -v b="$tail" 'BEGIN { printf "%d", n + int(a * r + 0.5) + int(b * r + 0.5) }')"
    vol="$(awk -v d="$floor_db" 'BEGIN { printf "%.6g", 10 ^ (-d / 20) }')"
    off=$(( n * 997 % 16000 ))
    sox -R -V1 "$wav" -p pad "$lead" "$tail" |
      sox -R -m -v 1 - -v "$vol" "|sox -R -n -r $rate -c 1 -b 16 -t wav - synth $(( samples + off ))s pinknoise trim ${off}s" \
        -b 16 "$wav.pad.wav" && mv "$wav.pad.wav" "$wav" || err "sox could not pad $wav"
    n=$((n + 1))
  done < <(paste -d' ' "$d/wav.scp" <(cut -d' ' -f2,3 "$d/utt2pad"))
  awk 'NR == FNR { l[$1] = $2; t[$1] = $3; next } { printf "%s %.6f\n", $1, $2 + l[$1] + t[$1] }' \
    "$d/utt2pad" "$d/utt2dur" > "$d/utt2dur.new"
  # The tail's SIL starts where the last phone ends (the CTM's times have
  # 3 decimals, utt2dur 6) and lasts to the padded end.
  awk 'function tail_sil(u) { e = dur[u] + l[u]; if (last > e) e = last
                              printf "%s 1 %.3f %.3f SIL\n", u, e, dur[u] + l[u] + t[u] - e }
       NR == FNR { l[$1] = $2; t[$1] = $3; next }
       FILENAME == ARGV[2] { dur[$1] = $2; next }
       $1 != prev { if (prev != "") tail_sil(prev)
                    printf "%s 1 0.000 %.3f SIL\n", $1, l[$1]; prev = $1 }
       { st = sprintf("%.3f", $3 + l[$1]); printf "%s %s %s %s %s\n", $1, $2, st, $4, $5; last = st + $4 }
       END { if (prev != "") tail_sil(prev) }' \
    "$d/utt2pad" "$d/utt2dur" "$d/phones.ctm" > "$d/phones.ctm.new"
  mv "$d/utt2dur.new" "$d/utt2dur"; mv "$d/phones.ctm.new" "$d/phones.ctm"
  if [ -f "$d/phone_frames.ark" ]; then
    "$here/ctm_to_phone_frames.pl" "$phones" "$d/utt2dur" "$d/phones.ctm" > "$d/phone_frames.ark" ||
      err "could not redo $d/phone_frames.ark"
  fi
done
echo "pad_silence.sh: $n utterances padded with $min to $max s of silence at each end" >&2
