#!/usr/bin/env bash
# utils/fix_data_dir.sh: makes a data directory valid: sorts every table,
# drops duplicate keys, keeps only the utterances present in every
# per-utterance file, and rebuilds spk2utt. The old files go to <dir>/.backup.
set -euo pipefail
usage="Usage: fix_data_dir.sh <data-dir>
Sorts (LC_ALL=C) utt2spk, text, wav.scp, segments, feats.scp, utt2dur,
utt2num_frames, cmvn.scp and spk2gender, keeps the first line of a repeated
key, keeps the utterances found in all of utt2spk, text, segments (or
wav.scp), feats.scp, utt2dur and utt2num_frames (those present), and writes
spk2utt from utt2spk. Originals are saved in <data-dir>/.backup/.
e.g.: fix_data_dir.sh data/train"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 1 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
data="$1"
export LC_ALL=C
[ -f "$data/utt2spk" ] || { echo "fix_data_dir.sh: $data/utt2spk not found" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$data/.backup"

sort_unique() {  # sorted by key, first line of each key kept
  local f="$data/$1"
  [ -f "$f" ] || return 0
  cp "$f" "$data/.backup/$1"
  awk '!seen[$1]++' "$data/.backup/$1" | sort -k1,1 -s > "$f"
  if [ "$(wc -l < "$f")" != "$(wc -l < "$data/.backup/$1")" ]; then
    echo "fix_data_dir.sh: $f: dropped $(( $(wc -l < "$data/.backup/$1") - $(wc -l < "$f") )) lines with repeated keys" >&2
  fi
}
utt_files="utt2spk text segments feats.scp utt2dur utt2num_frames"
for f in $utt_files wav.scp cmvn.scp spk2gender spk2utt; do sort_unique "$f"; done

awk '{ print $1 }' "$data/utt2spk" > "$tmp/utts"
n_before="$(wc -l < "$tmp/utts")"
intersect() {  # keeps the keys of $tmp/utts that are also keys of file $1
  awk '{ print $1 }' "$1" | comm -12 "$tmp/utts" - > "$tmp/utts.new"
  mv "$tmp/utts.new" "$tmp/utts"
}
for f in text segments feats.scp utt2dur utt2num_frames; do
  if [ -f "$data/$f" ]; then intersect "$data/$f"; fi
done
if [ -f "$data/segments" ] && [ -f "$data/wav.scp" ]; then
  "$here/filter_scp.pl" -f 2 "$data/wav.scp" "$data/segments" > "$tmp/seg"
  intersect "$tmp/seg"
elif [ -f "$data/wav.scp" ]; then
  intersect "$data/wav.scp"
fi

for f in $utt_files; do
  [ -f "$data/$f" ] || continue
  "$here/filter_scp.pl" "$tmp/utts" "$data/$f" > "$tmp/f"
  mv "$tmp/f" "$data/$f"
done
if [ -f "$data/segments" ] && [ -f "$data/wav.scp" ]; then
  awk '{ print $2 }' "$data/segments" > "$tmp/recs"
  "$here/filter_scp.pl" "$tmp/recs" "$data/wav.scp" > "$tmp/f"
  mv "$tmp/f" "$data/wav.scp"
elif [ -f "$data/wav.scp" ]; then
  "$here/filter_scp.pl" "$tmp/utts" "$data/wav.scp" > "$tmp/f"
  mv "$tmp/f" "$data/wav.scp"
fi
"$here/utt2spk_to_spk2utt.pl" "$data/utt2spk" | sort > "$data/spk2utt"
for f in cmvn.scp spk2gender; do
  [ -f "$data/$f" ] || continue
  "$here/filter_scp.pl" "$data/spk2utt" "$data/$f" > "$tmp/f"
  mv "$tmp/f" "$data/$f"
done
echo "fix_data_dir.sh: $data: kept $(wc -l < "$tmp/utts") of $n_before utterances" >&2
