#!/usr/bin/env bash
# utils/perturb_data_dir_speed.sh: a copy of a data directory whose audio is
# played <factor> times faster by sox (pitch moves with it), as Kaldi's speed
# perturbation does. The audio is not written: wav.scp gets sox pipes.
set -euo pipefail
usage="Usage: perturb_data_dir_speed.sh <factor> <src-dir> <dest-dir>
Writes <dest-dir> with utterance, speaker and recording ids prefixed by
sp<factor>-, wav.scp entries piped through 'sox ... speed <factor>',
segments times and utt2dur divided by <factor>. feats.scp, cmvn.scp and
utt2num_frames are not copied (recompute them). Typical factors: 0.9, 1.1.
e.g.: perturb_data_dir_speed.sh 0.9 data/train data/train_sp0.9"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
factor="$1"; src="$2"; dest="$3"
export LC_ALL=C
err() { echo "perturb_data_dir_speed.sh: $*" >&2; exit 1; }
if ! [[ "$factor" =~ ^[0-9]*\.?[0-9]+$ ]] || ! awk -v f="$factor" 'BEGIN { exit !(f > 0) }'; then
  err "<factor> must be a positive number, got '$factor'"
fi
[ -f "$src/wav.scp" ] || err "$src/wav.scp not found"
p="sp$factor-"
"$here/copy_data_dir.sh" --utt-prefix "$p" --spk-prefix "$p" "$src" "$dest"
rm -f "$dest/feats.scp" "$dest/cmvn.scp" "$dest/utt2num_frames"
# A file entry is read by sox directly, a pipe entry ("cmd |") feeds sox.
awk -v p="$p" -v f="$factor" '{
    key = $1; val = substr($0, length($1) + 1); sub(/^[ \t]+/, "", val); sub(/[ \t]+$/, "", val)
    if (val ~ /\|$/) print p key " " val " sox -t wav - -t wav - speed " f " |"
    else if (split(val, w, " ") == 1) print p key " sox " val " -t wav - speed " f " |"
    else { printf "perturb_data_dir_speed.sh: wav.scp line %d: cannot perturb entry %s (neither a file nor a pipe)\n", NR, key > "/dev/stderr"; exit 1 }
  }' "$src/wav.scp" | sort > "$dest/wav.scp"
if [ -f "$dest/segments" ]; then
  awk -v p="$p" -v f="$factor" '{ printf "%s %s%s %.3f %.3f\n", $1, p, $2, $3 / f, $4 < 0 ? -1 : $4 / f }' "$dest/segments" > "$dest/segments.tmp"
  mv "$dest/segments.tmp" "$dest/segments"
fi
if [ -f "$dest/utt2dur" ]; then
  awk -v f="$factor" '{ printf "%s %.3f\n", $1, $2 / f }' "$dest/utt2dur" > "$dest/utt2dur.tmp"
  mv "$dest/utt2dur.tmp" "$dest/utt2dur"
fi
echo "perturb_data_dir_speed.sh: wrote $dest (speed $factor) from $src" >&2
