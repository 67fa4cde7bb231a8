#!/usr/bin/env bash
# local/data_prep.sh: a Kaldi data directory from one LibriSpeech subset
# (openslr.org/12): <subset-dir>/<speaker>/<chapter>/<speaker>-<chapter>-<n>.flac
# with <speaker>-<chapter>.trans.txt beside them ("<utt> WORD WORD ..."), and
# SPEAKERS.TXT one level up ("ID | SEX | SUBSET | MINUTES | NAME").
# Speakers are <speaker>-<chapter>, as Kaldi's recipe has them (one
# recording session each, so per-speaker CMVN sees one channel).  FLAC is
# read directly by lipkit's programs (libsndfile): wav.scp lists the files.
set -euo pipefail
usage="Usage: local/data_prep.sh <librispeech-subset-dir> <data-dir>
e.g.: local/data_prep.sh /data/LibriSpeech/train-clean-100 data/train_clean_100"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
src="$1"; dst="$2"
export LC_ALL=C
here="$(cd "$(dirname "$0")" && pwd)"
err() { echo "data_prep.sh: $*" >&2; exit 1; }
[ -d "$src" ] || err "no such directory $src"
src="$(cd "$src" && pwd)"
speakers_file="$(dirname "$src")/SPEAKERS.TXT"
mkdir -p "$dst"
: > "$dst/wav.scp.tmp"; : > "$dst/text.tmp"; : > "$dst/utt2spk.tmp"; : > "$dst/spk2gender.tmp"
n_chapters=0
for spk_dir in "$src"/*/; do
  spk="$(basename "$spk_dir")"
  [[ "$spk" =~ ^[0-9]+$ ]] || err "unexpected directory $spk_dir (speaker directories are numbers)"
  gender=""
  if [ -f "$speakers_file" ]; then
    gender="$(awk -F'|' -v s="$spk" '$1 + 0 == s + 0 && $1 !~ /^;/ { g = $2; gsub(/ /, "", g); print tolower(g); exit }' "$speakers_file")"
  fi
  for ch_dir in "$spk_dir"*/; do
    ch="$(basename "$ch_dir")"
    trans="$ch_dir$spk-$ch.trans.txt"
    [ -f "$trans" ] || err "no transcript $trans"
    while read -r utt words; do
      [ -n "$utt" ] || continue
      f="$ch_dir$utt.flac"
      [ -f "$f" ] || err "$trans names $utt but $f does not exist"
      echo "$utt $f" >> "$dst/wav.scp.tmp"
      echo "$utt $words" >> "$dst/text.tmp"
      echo "$utt $spk-$ch" >> "$dst/utt2spk.tmp"
    done < "$trans"
    [ -n "$gender" ] && echo "$spk-$ch $gender" >> "$dst/spk2gender.tmp"
    n_chapters=$((n_chapters + 1))
  done
done
[ "$n_chapters" -gt 0 ] || err "no <speaker>/<chapter> directories under $src"
for f in wav.scp text utt2spk spk2gender; do sort -u "$dst/$f.tmp" > "$dst/$f"; rm -f "$dst/$f.tmp"; done
[ -s "$dst/spk2gender" ] || rm -f "$dst/spk2gender"
"$here/../utils/utt2spk_to_spk2utt.pl" "$dst/utt2spk" > "$dst/spk2utt"
awk '{ print $2 }' "$dst/wav.scp" | xargs soxi -D | paste -d ' ' <(awk '{ print $1 }' "$dst/wav.scp") - > "$dst/utt2dur"
"$here/../utils/validate_data_dir.sh" "$dst" >&2
echo "data_prep.sh: $(wc -l < "$dst/utt2spk") utterances of $n_chapters speaker-chapters from $src in $dst" >&2
