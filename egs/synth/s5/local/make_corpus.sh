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
for b in espeak-synth flite-synth; do command -v "$b" > /dev/null || err "$b not on PATH (build lipkit with make, then . ./path.sh)"; done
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
# Speakers to jobs, longest first, each to the least loaded job (LPT), so
# that no job waits on a late slow voice. Cost in espeak-ng words (measured
# here: about 0.65 ms a word): flite's clustergen voices slt, awb and rms take
# about 8 times as long a word, its diphone kal16 about the same; an espeak-ng
# speaker adds the start of its fresh engine (about 40 words).
jobs=$(( nj < num_speakers ? nj : num_speakers ))
rm -f "$plan"/job.*.spk "$corpus"/timings/*.txt "$corpus"/timings/*.dur
awk 'NR == FNR { f[$1] = ($2 == "flite" && $3 != "kal16" && $3 != "kal") ? 8 : 1; start[$1] = ($2 == "espeak") ? 40 : 0; next }
     { c[$2] += (NF - 5) * f[$2] } END { for (s in c) print s, c[s] + start[s] }' "$plan/speakers.txt" "$plan/utts.txt" |
  sort -k2,2nr -k1,1 |
  awk -v nj="$jobs" -v plan="$plan" '{ b = 1; for (j = 2; j <= nj; j++) if (load[j] < load[b]) b = j
       load[b] += $2; print $1 > (plan "/job." b ".spk") }'
start="$(date +%s.%N)"
# shellcheck disable=SC2086
$cmd --max-jobs-run "$nj" JOB=1:"$jobs" "$corpus/log/synth.JOB.log" \
  "$here/synth_speaker.sh" --noise "$noise" --reverb "$reverb" --audio-48k "$audio_48k" \
  --durations-out "$corpus/timings/JOB.dur" "$plan" "$plan/job.JOB.spk" "$corpus/wav" "$corpus/timings/JOB.txt"
elapsed="$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')"

mkdir -p "$data"
wav48=""
if "$audio_48k"; then wav48="$(cd "$corpus/wav/48k" && pwd)"; fi
total="$("$here/make_data_dirs.pl" --wav48-dir "$wav48" "$plan" "$corpus/timings" "$(cd "$corpus/wav/16k" && pwd)" "$data")"
echo "make_corpus.sh: $num_speakers speakers, $(wc -l < "$plan/utts.txt") utterances, $total s of audio in $elapsed s of synthesis ($(awk -v a="$total" -v b="$elapsed" 'BEGIN { printf "%.0f", a / b }')x real time, --nj $nj)" >&2
