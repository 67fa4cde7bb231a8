#!/usr/bin/env bash
# Builds a small synthetic RGB-D data set for the face programs' tests:
#   make-data.sh <dir> [num-frames]
# <dir> gets arkit51_names.txt, generic.mdl (5 mm grid), subject.mdl
# (subject 3), bsc_true.ark and pose_true.ark (utterance utt0001), synth/
# (the rendered utterance, 320 x 240) and rgbd.list ("utt0001 synth/utt0001").
# Everything is made by the programs themselves, deterministically.
set -euo pipefail
d=$1
n=${2:-16}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$d"
cp "$here/arkit51_names.txt" "$d/"
cd "$d"
{
  bsc-make-generic-model --grid-spacing=5 arkit51_names.txt generic.mdl
  bsc-make-subject generic.mdl 3 subject.mdl
  bsc-synth-trajectory --seed=4 subject.mdl 1 "$n" ark:bsc_true.ark ark:pose_true.ark
  bsc-synth-rgbd --width=320 --height=240 --fx=262.5 --fy=262.5 subject.mdl \
    ark:bsc_true.ark ark:pose_true.ark synth
} 2> make-data.log
cp synth/rgbd.list rgbd.list
