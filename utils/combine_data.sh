#!/usr/bin/env bash
# utils/combine_data.sh: merges data directories into one.
set -euo pipefail
usage="Usage: combine_data.sh <dest-dir> <src-dir1> <src-dir2> ...
Concatenates and sorts each table that every source has (a table that only
some have is left out, with a warning), rebuilds spk2utt, and fails if an
utterance or speaker id is in two sources (rename one with copy_data_dir.sh).
e.g.: combine_data.sh data/train_sp data/train data/train_sp0.9 data/train_sp1.1"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -lt 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
dest="$1"; shift
export LC_ALL=C
err() { echo "combine_data.sh: $*" >&2; exit 1; }
for d in "$@"; do
  [ -f "$d/utt2spk" ] || err "$d/utt2spk not found"
  [ "$(cd "$d" && pwd)" != "$(mkdir -p "$dest" && cd "$dest" && pwd)" ] || err "<dest-dir> $dest is also a source"
done
segs=0
for d in "$@"; do if [ -f "$d/segments" ]; then segs=$((segs + 1)); fi; done
[ "$segs" -eq 0 ] || [ "$segs" -eq $# ] || err "some sources have segments and some do not"

for f in utt2spk text segments wav.scp feats.scp utt2dur utt2num_frames utt2lang cmvn.scp spk2gender; do
  have=(); lack=()
  for d in "$@"; do if [ -f "$d/$f" ]; then have+=("$d/$f"); else lack+=("$d"); fi; done
  [ ${#have[@]} -gt 0 ] || continue
  if [ ${#lack[@]} -gt 0 ]; then
    echo "combine_data.sh: warning: leaving out $f, which ${lack[*]} lack(s)" >&2; rm -f "$dest/$f"; continue
  fi
  # A speaker's cmvn.scp or spk2gender line, or a recording shared by
  # segments of several sources, may repeat exactly; other repeats are errors.
  msg="$(awk '{ k = $1; if (k in line) { if (line[k] != $0) { print "id " k " is in " file[k] " and " FILENAME; exit 1 } next }
              line[k] = $0; file[k] = FILENAME }' "${have[@]}")" || err "$msg"
  if [ "$f" = wav.scp ] || [ "$f" = cmvn.scp ] || [ "$f" = spk2gender ]; then
    sort -u "${have[@]}" > "$dest/$f"
  else
    msg="$(sort "${have[@]}" | awk -v f="$f" '$1 == prev { print "id " $1 " is in two sources (" f ")"; exit 1 } { prev = $1 }')" || err "$msg"
    sort "${have[@]}" > "$dest/$f"
  fi
done
"$here/utt2spk_to_spk2utt.pl" "$dest/utt2spk" | sort > "$dest/spk2utt"
echo "combine_data.sh: combined $# directories into $dest ($(wc -l < "$dest/utt2spk") utterances)" >&2
