#!/usr/bin/env bash
# local/run_smbr.sh: lattice-free sMBR sequence training of cross-entropy
# networks (steps/train_nnet.sh directories, e.g. exp/dnn100 and exp/dnn60)
# from the monophone alignments of the training data; each <ce-dir> gives
# exp/smbr_<name of ce-dir> with its held-out curve.
#   cd egs/synth/s5 && . ./path.sh && local/run_smbr.sh exp/dnn100 exp/dnn60
# Prints, per network, the held-out sMBR objective per epoch and the
# held-out frame accuracy before and after.
set -euo pipefail
nj=2
num_iters=4
learn_rate=0.00001
xent_regularize=0
ali=exp/mono_ali_train
. utils/parse_options.sh
if [ $# -lt 1 ]; then
  echo "Usage: local/run_smbr.sh [--nj N] [--num-iters N] [--learn-rate R] <ce-dir> [<ce-dir> ...]" >&2
  exit 1
fi
for ce in "$@"; do
  dir=exp/smbr_$(basename "$ce")
  steps/train_nnet_smbr.sh --nj "$nj" --num-iters "$num_iters" --learn-rate "$learn_rate" \
    --xent-regularize "$xent_regularize" "$ce" "$ali" "$dir"
  awk -F'\t' -v n="$dir" '!/^#/ { if ($1 == 0) a0 = $3; obj = obj " " $2; a = $3 }
    END { printf "%s: held-out sMBR objective per epoch:%s; frame accuracy %s%% -> %s%%\n", n, obj, a0, a }' \
    "$dir/curve.tsv"
done
