#!/usr/bin/env bash
# utils/copy_data_dir.sh: copies a data directory, optionally renaming
# utterances and speakers with a prefix or suffix.
set -euo pipefail
utt_prefix=""
utt_suffix=""
spk_prefix=""
spk_suffix=""
usage="Usage: copy_data_dir.sh [options] <src-dir> <dest-dir>
Copies the tables of <src-dir> (utt2spk, text, wav.scp, segments, feats.scp,
utt2dur, utt2num_frames, cmvn.scp, spk2gender) and writes spk2utt, adding the
prefixes and suffixes to utterance and speaker ids. With segments, recording
ids in wav.scp are kept as they are. Keep speaker ids prefixes of utterance
ids (e.g. --utt-prefix and --spk-prefix alike) so the tables stay sorted alike.
Options:
  --utt-prefix P  --utt-suffix S   added to utterance ids
  --spk-prefix P  --spk-suffix S   added to speaker ids
e.g.: copy_data_dir.sh --utt-prefix sp1.1- --spk-prefix sp1.1- data/train data/train_sp1.1"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
src="$1"; dest="$2"
export LC_ALL=C
[ -f "$src/utt2spk" ] || { echo "copy_data_dir.sh: $src/utt2spk not found" >&2; exit 1; }
mkdir -p "$dest"
[ "$(cd "$src" && pwd)" != "$(cd "$dest" && pwd)" ] || { echo "copy_data_dir.sh: <src-dir> and <dest-dir> are the same" >&2; exit 1; }

rename() {  # <prefix> <suffix> <in> <out>: renames the first field
  awk -v p="$1" -v s="$2" '{ print p $1 s substr($0, length($1) + 1) }' "$3" | sort -k1,1 -s > "$4"
}
awk -v up="$utt_prefix" -v us="$utt_suffix" -v sp="$spk_prefix" -v ss="$spk_suffix" \
  '{ print up $1 us, sp $2 ss }' "$src/utt2spk" | sort > "$dest/utt2spk"
"$here/utt2spk_to_spk2utt.pl" "$dest/utt2spk" | sort > "$dest/spk2utt"
for f in text segments feats.scp utt2dur utt2num_frames utt2lang; do
  if [ -f "$src/$f" ]; then rename "$utt_prefix" "$utt_suffix" "$src/$f" "$dest/$f"; fi
done
if [ -f "$src/wav.scp" ]; then
  if [ -f "$src/segments" ]; then cp "$src/wav.scp" "$dest/wav.scp"
  else rename "$utt_prefix" "$utt_suffix" "$src/wav.scp" "$dest/wav.scp"; fi
fi
for f in cmvn.scp spk2gender; do
  if [ -f "$src/$f" ]; then rename "$spk_prefix" "$spk_suffix" "$src/$f" "$dest/$f"; fi
done
echo "copy_data_dir.sh: copied $src to $dest" >&2
