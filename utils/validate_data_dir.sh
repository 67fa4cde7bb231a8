#!/usr/bin/env bash
# utils/validate_data_dir.sh: checks a Kaldi data directory and exits 1 with
# a message naming the file, the line and what was expected at the first
# problem found.
set -euo pipefail
no_text=false
no_wav=false
usage="Usage: validate_data_dir.sh [--no-text true] [--no-wav true] <data-dir>
Checks that utt2spk and spk2utt agree; that every table is sorted (LC_ALL=C),
has unique keys and covers exactly the utterances (text, wav.scp or
segments, feats.scp, utt2dur, utt2num_frames) or the speakers (cmvn.scp,
spk2gender); and the field formats. text and wav.scp are required unless
--no-text / --no-wav; the other files are checked where present.
e.g.: validate_data_dir.sh data/train"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 1 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
data="$1"
export LC_ALL=C
die() { echo "validate_data_dir.sh: $*" >&2; exit 1; }
[ -d "$data" ] || die "no such directory $data"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Sorted, unique keys, at least <min> fields per line; writes the keys.
check_table() {
  local f="$1" min="$2" msg
  [ -s "$f" ] || die "$f is missing or empty"
  msg="$(awk -v f="$f" -v min="$min" -v keys="$tmp/keys" '
    /^[ \t]/ || /[ \t]$/ { printf "%s line %d: leading or trailing whitespace", f, NR; bad = 1; exit }
    NF < min { printf "%s line %d: expected at least %d fields, got %d: %s", f, NR, min, NF, $0; bad = 1; exit }
    NR > 1 && $1 == prev { printf "%s line %d: duplicate key %s", f, NR, $1; bad = 1; exit }
    NR > 1 && $1 < prev { printf "%s line %d: not sorted (key %s after %s); run utils/fix_data_dir.sh", f, NR, $1, prev; bad = 1; exit }
    { prev = $1; print $1 > keys }
    END { exit bad }' "$f")" || die "$msg"
}

# The keys of <file> must equal the list <ref> (<what>: utterances/speakers).
same_keys() {
  local f="$1" ref="$2" what="$3" extra missing
  extra="$(comm -23 "$tmp/keys" "$ref" | head -3 | tr '\n' ' ')"
  missing="$(comm -13 "$tmp/keys" "$ref" | head -3 | tr '\n' ' ')"
  [ -z "$extra" ] || die "$f has keys that are not $what in utt2spk: $extra"
  [ -z "$missing" ] || die "$f lacks $what that utt2spk has: $missing"
}

check_table "$data/utt2spk" 2
awk -v f="$data/utt2spk" 'NF != 2 { printf "%s line %d: expected \"utt spk\", got: %s\n", f, NR, $0; exit 1 }' \
  "$data/utt2spk" >&2 || exit 1
cp "$tmp/keys" "$tmp/utts"
awk '{ print $2 }' "$data/utt2spk" | sort -u > "$tmp/spks"

check_table "$data/spk2utt" 2
same_keys "$data/spk2utt" "$tmp/spks" speakers
"$here/spk2utt_to_utt2spk.pl" "$data/spk2utt" | sort > "$tmp/u2s"
cmp -s "$tmp/u2s" "$data/utt2spk" || die "$data/spk2utt does not match $data/utt2spk (regenerate it with utils/utt2spk_to_spk2utt.pl)"

if [ -f "$data/text" ] || ! "$no_text"; then
  check_table "$data/text" 1
  same_keys "$data/text" "$tmp/utts" utterances
fi

if [ -f "$data/segments" ]; then
  check_table "$data/segments" 4
  same_keys "$data/segments" "$tmp/utts" utterances
  awk -v f="$data/segments" 'NF != 4 || $3 !~ /^[0-9.]+$/ || $4 !~ /^-?[0-9.]+$/ || ($4 >= 0 && $4 <= $3) {
    printf "%s line %d: expected \"utt recording start end\" with start < end (seconds), got: %s\n", f, NR, $0; exit 1 }' \
    "$data/segments" >&2 || exit 1
  awk '{ print $2 }' "$data/segments" | sort -u > "$tmp/recs"
  check_table "$data/wav.scp" 2
  missing="$(comm -13 "$tmp/keys" "$tmp/recs" | head -3 | tr '\n' ' ')"
  [ -z "$missing" ] || die "$data/wav.scp lacks recordings named in segments: $missing"
elif [ -f "$data/wav.scp" ] || ! "$no_wav"; then
  check_table "$data/wav.scp" 2
  same_keys "$data/wav.scp" "$tmp/utts" utterances
fi

for f in feats.scp utt2dur utt2num_frames; do
  [ -f "$data/$f" ] || continue
  check_table "$data/$f" 2
  same_keys "$data/$f" "$tmp/utts" utterances
done
if [ -f "$data/utt2dur" ]; then
  awk -v f="$data/utt2dur" 'NF != 2 || $2 !~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/ || $2 <= 0 {
    printf "%s line %d: expected \"utt seconds\" with seconds > 0, got: %s\n", f, NR, $0; exit 1 }' "$data/utt2dur" >&2 || exit 1
fi
if [ -f "$data/utt2num_frames" ]; then
  awk -v f="$data/utt2num_frames" 'NF != 2 || $2 !~ /^[0-9]+$/ {
    printf "%s line %d: expected \"utt frames\", got: %s\n", f, NR, $0; exit 1 }' "$data/utt2num_frames" >&2 || exit 1
fi
for f in cmvn.scp spk2gender; do
  [ -f "$data/$f" ] || continue
  check_table "$data/$f" 2
  same_keys "$data/$f" "$tmp/spks" speakers
done
if [ -f "$data/spk2gender" ]; then
  awk -v f="$data/spk2gender" 'NF != 2 || ($2 != "m" && $2 != "f") {
    printf "%s line %d: expected \"spk m|f\", got: %s\n", f, NR, $0; exit 1 }' "$data/spk2gender" >&2 || exit 1
fi
echo "validate_data_dir.sh: $data is a valid data directory ($(wc -l < "$tmp/utts") utterances, $(wc -l < "$tmp/spks") speakers)" >&2
