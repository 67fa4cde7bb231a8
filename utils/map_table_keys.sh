#!/usr/bin/env bash
# utils/map_table_keys.sh: gives the entries of a table to the utterances
# derived from them (utils/augment_data_dir.sh's <dst>/utt2orig: '<new>
# <orig>' lines): reads a text table (an scp file, or a text archive of
# one-line entries such as alignments: '<key> <value...>') on stdin and
# writes, for every entry whose key is an <orig>, one entry per <new> with
# the same value, sorted by key.  --keep-original true also writes the
# input's own entries.  Keys of the map that have no entry are counted on
# stderr; exits 1 if none of them had one.
set -euo pipefail
keep_original=false
usage="Usage: utils/map_table_keys.sh [--keep-original BOOL] <utt2orig> < in.txt > out.txt
e.g.: copy-int-vector 'ark:gunzip -c exp/tri3_ali/ali.1.gz |' ark,t:- | utils/map_table_keys.sh data/train_aug/utt2orig"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/parse_options.sh"
if [ $# -ne 1 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
map="$1"
[ -s "$map" ] || { echo "map_table_keys.sh: $map is missing or empty" >&2; exit 1; }
export LC_ALL=C
awk -v keep="$keep_original" -v mapfile="$map" '
  NR == FNR { k[$2] = k[$2] " " $1; want[$1] = 1; next }
  {
    if (keep == "true") print
    if ($1 in k) {
      n = split(substr(k[$1], 2), ids, " ")
      line = $0; sub(/^[^ \t]+/, "", line)
      for (i = 1; i <= n; i++) { print ids[i] line; got[ids[i]] = 1 }
    }
  }
  END {
    for (u in want) if (!(u in got)) missing++
    if (missing > 0) printf "map_table_keys.sh: %d of the keys in %s had no entry\n", missing, mapfile > "/dev/stderr"
    if (length(got) == 0) exit 1
  }' "$map" - | sort -k1,1 -s
