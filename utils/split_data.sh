#!/usr/bin/env bash
# utils/split_data.sh: splits a data directory into N parts for N parallel
# jobs: <data>/split<N>utt/{1..N} by utterance (the default), or
# <data>/split<N>/{1..N} with --per-spk true, where no speaker is cut in two.
set -euo pipefail
per_spk=false
usage="Usage: split_data.sh [--per-spk true] <data-dir> <num-splits>
Writes <data-dir>/split<N>utt/1 .. N (by utterance), or with --per-spk true
<data-dir>/split<N>/1 .. N keeping each speaker in one part (needed for
per-speaker adaptation), each a data directory of about equal size. Parts
are contiguous in sorted order, so concatenating them gives the original.
e.g.: split_data.sh data/train 4   # then: run.pl JOB=1:4 ... data/train/split4utt/JOB"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
data="$1"; nj="$2"
export LC_ALL=C
err() { echo "split_data.sh: $*" >&2; exit 1; }
[[ "$nj" =~ ^[1-9][0-9]*$ ]] || err "<num-splits> must be a positive integer, got '$nj'"
[ -f "$data/utt2spk" ] || err "$data/utt2spk not found"
[ -f "$data/spk2utt" ] || err "$data/spk2utt not found (run utils/fix_data_dir.sh $data)"
if "$per_spk"; then units="$data/spk2utt"; out="$data/split$nj"; what=speakers
else units="$data/utt2spk"; out="$data/split${nj}utt"; what=utterances; fi
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Each unit (a speaker, or one utterance) goes to the current part; a part is
# closed before a unit that would take it further past its share j*n/N than it
# is short of it, or when every later part needs one of the units left.
awk -v N="$nj" -v per_spk="$per_spk" -v dir="$tmp" -v what="$what" -v f="$units" '
  { line[NR] = per_spk == "true" ? $0 : $1 " " $1; c = per_spk == "true" ? NF - 1 : 1; cnt[NR] = c; n += c }
  END {
    if (NR < N) { printf "split_data.sh: %s has %d %s, fewer than %d splits\n", f, NR, what, N > "/dev/stderr"; exit 1 }
    j = 1; cum = 0; size = 0
    for (k = 1; k <= NR; k++) {
      if (j < N && size > 0 && (cum + cnt[k] / 2 > j * n / N || NR - k + 1 == N - j)) { j++; size = 0 }
      m = split(line[k], w, " ")
      for (i = 2; i <= m; i++) print w[i] > (dir "/" j)
      cum += cnt[k]; size += cnt[k]
    }
  }' "$units"
rm -rf "$out"
for j in $(seq "$nj"); do
  sort "$tmp/$j" > "$tmp/$j.sorted"
  "$here/subset_data_dir.sh" --utt-list "$tmp/$j.sorted" "$data" "$out/$j" 2> "$tmp/log" || { cat "$tmp/log" >&2; exit 1; }
done
echo "split_data.sh: split $data into $nj parts by $what in $out" >&2
