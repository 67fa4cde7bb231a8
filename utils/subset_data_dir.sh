#!/usr/bin/env bash
# utils/subset_data_dir.sh: copies part of a data directory.
set -euo pipefail
utt_list=""
spk_list=""
first=false
last=false
usage="Usage: subset_data_dir.sh [options] <src-dir> <num-utt> <dest-dir>
       subset_data_dir.sh --utt-list <file> | --spk-list <file> <src-dir> <dest-dir>
Keeps <num-utt> utterances spread evenly over <src-dir> (or the first or last
ones), or the utterances (first field of each line) in --utt-list, or all
utterances of the speakers in --spk-list; writes every table of <src-dir>
filtered to them, and spk2utt.
Options:
  --utt-list FILE   keep these utterances
  --spk-list FILE   keep these speakers
  --first true      the first <num-utt> utterances
  --last true       the last <num-utt> utterances
e.g.: subset_data_dir.sh data/train 1000 data/train_1k"
here="$(dirname "$0")"
. "$here/parse_options.sh"
export LC_ALL=C
err() { echo "subset_data_dir.sh: $*" >&2; exit 1; }
if [ -n "$utt_list$spk_list" ]; then
  [ $# -eq 2 ] || { printf '%s\n' "$usage" >&2; exit 1; }
  src="$1"; dest="$2"; num=""
else
  [ $# -eq 3 ] || { printf '%s\n' "$usage" >&2; exit 1; }
  src="$1"; num="$2"; dest="$3"
  [[ "$num" =~ ^[1-9][0-9]*$ ]] || err "<num-utt> must be a positive integer, got '$num'"
fi
[ -f "$src/utt2spk" ] || err "$src/utt2spk not found"
[ "$(cd "$src" && pwd)" != "$(mkdir -p "$dest" && cd "$dest" && pwd)" ] || err "<src-dir> and <dest-dir> are the same"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

if [ -n "$utt_list" ]; then
  [ -f "$utt_list" ] || err "--utt-list $utt_list not found"
  "$here/filter_scp.pl" "$utt_list" "$src/utt2spk" > "$tmp/utt2spk"
elif [ -n "$spk_list" ]; then
  [ -f "$spk_list" ] || err "--spk-list $spk_list not found"
  "$here/filter_scp.pl" -f 2 "$spk_list" "$src/utt2spk" > "$tmp/utt2spk"
else
  total="$(wc -l < "$src/utt2spk")"
  [ "$num" -le "$total" ] || err "asked for $num utterances but $src has $total"
  if "$first"; then head -n "$num" "$src/utt2spk" > "$tmp/utt2spk"
  elif "$last"; then tail -n "$num" "$src/utt2spk" > "$tmp/utt2spk"
  else  # utterance i of <num> is the floor((i + 0.5) * total / num)-th
    awk -v n="$num" -v t="$total" 'BEGIN { for (i = 0; i < n; i++) want[int((i + 0.5) * t / n) + 1] = 1 }
      (NR in want)' "$src/utt2spk" > "$tmp/utt2spk"
  fi
fi
[ -s "$tmp/utt2spk" ] || err "no utterances selected from $src"
cp "$tmp/utt2spk" "$dest/utt2spk"
for f in text segments feats.scp utt2dur utt2num_frames utt2lang; do
  if [ -f "$src/$f" ]; then "$here/filter_scp.pl" "$dest/utt2spk" "$src/$f" > "$dest/$f"; fi
done
if [ -f "$src/wav.scp" ]; then
  if [ -f "$src/segments" ]; then
    awk '{ print $2 }' "$dest/segments" > "$tmp/recs"
    "$here/filter_scp.pl" "$tmp/recs" "$src/wav.scp" > "$dest/wav.scp"
  else
    "$here/filter_scp.pl" "$dest/utt2spk" "$src/wav.scp" > "$dest/wav.scp"
  fi
fi
"$here/utt2spk_to_spk2utt.pl" "$dest/utt2spk" | sort > "$dest/spk2utt"
for f in cmvn.scp spk2gender; do
  if [ -f "$src/$f" ]; then "$here/filter_scp.pl" "$dest/spk2utt" "$src/$f" > "$dest/$f"; fi
done
echo "subset_data_dir.sh: $dest: $(wc -l < "$dest/utt2spk") utterances, $(wc -l < "$dest/spk2utt") speakers from $src" >&2
