#!/usr/bin/env bash
# local/make_corpus.sh: the synthetic corpus of egs/synth: TTS voices as
# speakers reading fortune-file sentences, with the engines' own phone
# timings as ground truth. The same options and seed give the same corpus.
set -euo pipefail
seed=1
num_speakers=20
utts_per_speaker=10
first_speaker=0
first_sentence=0
hours=0
noise=false
reverb=false
audio_48k=false
nj=2
cmd=""
text_files="/usr/share/games/fortunes/fortunes /usr/share/games/fortunes/literature /usr/share/games/fortunes/riddles"
usage="Usage: local/make_corpus.sh [options] <corpus-dir> <data-dir>
Writes audio to <corpus-dir>/wav/16k (and 48k), and Kaldi data directories
<data-dir>/{train,dev,test} (wav.scp text utt2spk spk2utt spk2gender utt2dur,
phones.ctm: '<utt> 1 <start> <dur> <ARPAbet phone>' covering each utterance,
and phone_frames.ark: a text archive of phone ids (<data-dir>/phones.txt) per
10 ms frame, frames as Kaldi's features count them: 25 ms windows, snip-edges),
plus <data-dir>/{train,dev,test}_48k with --audio-48k true.
Every 10th speaker (from the 2nd) is a test voice, every 10th (from the
3rd) a dev voice: no voice is in two sets.
Options:
  --seed N               corpus seed (default $seed)
  --num-speakers N       voices, at most 108 (default $num_speakers)
  --utts-per-speaker N   (default $utts_per_speaker)
  --first-speaker K      skip the seed's first K voices (default $first_speaker): a second
                         corpus with the same seed then shares no voice with the first
  --first-sentence S     skip the first S sentences (default $first_sentence)
  --hours H              if > 0, utterances per speaker for about H hours in all
                         (estimated at 3 s an utterance; the log gives the real total)
  --noise true           white noise at 10..30 dB SNR
  --reverb true          sox room reverberation
  --audio-48k true       48 kHz copies for the audio-visual part
  --nj N                 parallel jobs (default $nj)
  --cmd CMD              job runner (default utils/run.pl; utils/slurm.pl on a cluster)
  --text-files 'F...'    fortune files for the sentences
e.g.: local/make_corpus.sh --num-speakers 4 --utts-per-speaker 3 corpus data"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
corpus="$1"; data="$2"
export LC_ALL=C
[ -n "$cmd" ] || cmd="$here/../utils/run.pl"
err() { echo "make_corpus.sh: $*" >&2; exit 1; }
[[ "$nj" =~ ^[1-9][0-9]*$ ]] || err "--nj must be a positive integer, got '$nj'"
command -v espeak-synth > /dev/null || err "espeak-synth not on PATH (build lipkit with make, then . ./path.sh)"
for t in $text_files; do [ -f "$t" ] || err "text file $t not found (install fortunes-min)"; done
if awk -v h="$hours" 'BEGIN { exit !(h > 0) }'; then
  utts_per_speaker="$(awk -v h="$hours" -v n="$num_speakers" 'BEGIN { u = h * 3600 / (3.0 * n); print (u < 1) ? 1 : int(u + 0.999) }')"
fi
plan="$corpus/plan"
mkdir -p "$plan" "$corpus/log" "$corpus/timings"
# shellcheck disable=SC2086
"$here/make_text.pl" --seed "$seed" $text_files > "$plan/sentences.txt"
"$here/make_plan.pl" --seed "$seed" --num-speakers "$num_speakers" --utts-per-speaker "$utts_per_speaker" \
  --first-speaker "$first_speaker" --first-sentence "$first_sentence" "$plan/sentences.txt" "$plan"
awk '{ print $1 }' "$plan/speakers.txt" > "$plan/speaker_list"
start="$(date +%s.%N)"
# shellcheck disable=SC2086
$cmd --max-jobs-run "$nj" JOB=1:"$num_speakers" "$corpus/log/synth.JOB.log" \
  "$here/synth_speaker.sh" --noise "$noise" --reverb "$reverb" --audio-48k "$audio_48k" \
  "$plan" JOB "$corpus/wav" "$corpus/timings/JOB.txt"
elapsed="$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')"

wav16="$(cd "$corpus/wav/16k" && pwd)"
# Phone ids for the frame archives: <eps> 0, SIL 1, the 39 ARPAbet phones 2..40.
mkdir -p "$data"
cat "$here/espeak_to_arpabet.txt" "$here/flite_to_arpabet.txt" | sed 's/\(^\|\s\)#\s.*//' |
  awk '!/^#/ && NF > 1 { for (i = 2; i <= NF; i++) if ($i != "-" && $i != "SIL") print $i }' | sort -u |
  awk 'BEGIN { print "<eps> 0"; print "SIL 1" } { print $1, NR + 1 }' > "$data/phones.txt"
for set in train dev test; do
  d="$data/$set"
  awk -v s="$set" '$5 == s { print $1 }' "$plan/speakers.txt" > "$plan/$set.spk"
  if [ ! -s "$plan/$set.spk" ]; then echo "make_corpus.sh: no $set speakers" >&2; rm -rf "$d"; continue; fi
  mkdir -p "$d"
  awk 'NR == FNR { want[$1] = 1; next } ($2 in want)' "$plan/$set.spk" "$plan/utts.txt" | sort > "$plan/$set.utts"
  awk '{ print $1, $2 }' "$plan/$set.utts" > "$d/utt2spk"
  awk '{ printf "%s", $1; for (i = 6; i <= NF; i++) printf " %s", $i; print "" }' "$plan/$set.utts" > "$d/text"
  awk -v w="$wav16" '{ print $1, w "/" $1 ".wav" }' "$plan/$set.utts" > "$d/wav.scp"
  awk 'NR == FNR { want[$1] = 1; next } ($1 in want) { print $1, $4 }' "$plan/$set.spk" "$plan/speakers.txt" | sort > "$d/spk2gender"
  "$here/../utils/utt2spk_to_spk2utt.pl" "$d/utt2spk" | sort > "$d/spk2utt"
  awk '{ print $2 }' "$d/wav.scp" | xargs soxi -D | paste -d ' ' <(awk '{ print $1 }' "$d/wav.scp") - > "$d/utt2dur"
  : > "$d/phones.ctm"
  while read -r spk; do
    j="$(grep -n -x -F "$spk" "$plan/speaker_list" | cut -d: -f1)"
    engine="$(awk -v s="$spk" '$1 == s { print $2 }' "$plan/speakers.txt")"
    "$here/timings_to_ctm.pl" "$here/${engine}_to_arpabet.txt" < "$corpus/timings/$j.txt" >> "$d/phones.ctm"
  done < "$plan/$set.spk"
  sort -k1,1 -s "$d/phones.ctm" -o "$d/phones.ctm"
  "$here/ctm_to_phone_frames.pl" "$data/phones.txt" "$d/utt2dur" "$d/phones.ctm" > "$d/phone_frames.ark"
  "$here/../utils/validate_data_dir.sh" "$d"
  if "$audio_48k"; then
    "$here/../utils/copy_data_dir.sh" "$d" "${d}_48k" 2> /dev/null
    wav48="$(cd "$corpus/wav/48k" && pwd)"
    awk -v w="$wav48" '{ print $1, w "/" $1 ".wav" }' "$d/wav.scp" > "${d}_48k/wav.scp"
    cp "$d/phones.ctm" "$d/phone_frames.ark" "${d}_48k/"
  fi
done
total="$(for set in train dev test; do if [ -f "$data/$set/utt2dur" ]; then cat "$data/$set/utt2dur"; fi; done |
  awk '{ s += $2 } END { printf "%.1f", s }')"
echo "make_corpus.sh: $num_speakers speakers, $(wc -l < "$plan/utts.txt") utterances, $total s of audio in $elapsed s of synthesis ($(awk -v a="$total" -v b="$elapsed" 'BEGIN { printf "%.0f", a / b }')x real time, --nj $nj)" >&2
