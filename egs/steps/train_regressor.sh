#!/usr/bin/env bash
# Trains a BSC regressor with nnet-regress and leaves a directory that
# local/animate.sh and local/evaluate.sh use: the acoustic model cut at its
# bottleneck, frozen, with a linear head trained on MAE (the paper), or with
# --random-init true the same network from a random start (the baseline).
# Writes <dir>/final.nnet, target_names.txt (its output columns),
# fbank.conf (the features it expects), train/ (checkpoints, curve.tsv;
# rerunning resumes), curve.png (utils/plot_curve.sh, if gnuplot is there)
# and log/regress.log.  Prints (stderr) a line per epoch of curve.tsv (MAE)
# and the lowest held-out MAE (steps/lib/curve_lines.sh).
set -euo pipefail

# Begin configuration section.
random_init=false
target_names=          # names of the label columns (default conf/bsc_names_51.txt)
target_columns=        # the columns learnt (default conf/bsc_names_speech32.txt)
fbank_config=          # compute-lmfb options of the features (default egs/synth/s5/conf/lmfb60.conf)
num_threads=1
regress_opts=          # further nnet-regress options, e.g. "--learn-rate=0.005 --min-iters=5"
# End configuration section.

echo "$0 $*" >&2
# The tree's root from this script's real location (steps/ is often a link).
root="$(cd "$(dirname "$0")" && cd "$(pwd -P)/../.." && pwd)"
. "$root/utils/parse_options.sh"
. "$root/egs/steps/lib/curve_lines.sh"

if [ $# -ne 6 ]; then
  echo "Usage: steps/train_regressor.sh [options] <am-dir> <train-data> <train-labels> <cv-data> <cv-labels> <dir>" >&2
  echo "<am-dir>/final.nnet: the acoustic model; <*-data>/feats.scp: 60 fps filterbanks;" >&2
  echo "<*-labels>/bsc_fit.scp: the BSC labels, one row per feature frame." >&2
  echo " e.g.: steps/train_regressor.sh --random-init true exp/dnn data/av/train exp/av/train \\" >&2
  echo "         data/av/dev exp/av/dev exp/regress_rand" >&2
  echo "main options (for others, see top of script file)" >&2
  echo "  --random-init <bool>     # the random-initialisation baseline (default $random_init)" >&2
  echo "  --regress-opts <opts>    # nnet-regress options" >&2
  exit 1
fi
am=$1; train=$2; train_lab=$3; cv=$4; cv_lab=$5; dir=$6
[ -n "$target_names" ] || target_names="$root/conf/bsc_names_51.txt"
[ -n "$target_columns" ] || target_columns="$root/conf/bsc_names_speech32.txt"
[ -n "$fbank_config" ] || fbank_config="$root/egs/synth/s5/conf/lmfb60.conf"
for f in "$am/final.nnet" "$train/feats.scp" "$train_lab/bsc_fit.scp" "$cv/feats.scp" "$cv_lab/bsc_fit.scp" \
         "$target_names" "$target_columns" "$fbank_config"; do
  [ -s "$f" ] || { echo "$0: $f is missing or empty" >&2; exit 1; }
done
mkdir -p "$dir/log"
# The epochs of this run (a rerun that resumes prints only the new ones).
rows=$(curve_rows "$dir/train/curve.tsv")
echo "$0: training $dir from $($random_init && echo "a random start" || echo "$am") (log: $dir/log/regress.log)" >&2
# shellcheck disable=SC2086
nnet-regress $regress_opts --random-init="$random_init" --target-names="$target_names" \
  --target-columns="$target_columns" --num-threads="$num_threads" \
  --cv-feats="scp:$cv/feats.scp" --cv-targets="scp:$cv_lab/bsc_fit.scp" --checkpoint-dir="$dir/train" \
  "$am/final.nnet" "scp:$train/feats.scp" "scp:$train_lab/bsc_fit.scp" "$dir/final.nnet" \
  2> "$dir/log/regress.log" || { echo "$0: nnet-regress failed (see $dir/log/regress.log)" >&2; exit 1; }
curve_epoch_lines "$0" "$dir/train/curve.tsv" "$rows" MAE >&2
cp "$target_columns" "$dir/target_names.txt"
cp "$fbank_config" "$dir/fbank.conf"
"$root/utils/plot_curve.sh" --title "$(basename "$dir"): MAE regression" "$dir/train/curve.tsv" "$dir/curve.png" \
  2> "$dir/log/plot.log" || echo "$0: no $dir/curve.png, see $dir/log/plot.log" >&2
tail -n 1 "$dir/log/regress.log" >&2
curve_summary "$0" "$dir/train/curve.tsv" "$dir/curve.png" MAE >&2
