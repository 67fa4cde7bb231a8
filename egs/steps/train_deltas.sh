#!/usr/bin/env bash
# Tied-state triphone GMM-HMMs on the features of the alignment directory
# (Kaldi's steps/train_deltas.sh): decision-tree statistics from the
# alignments, automatic questions, a tree with <num-leaves> leaves, one
# Gaussian per leaf mixed up to <tot-gauss>, the old alignments converted to
# the new tree, then EM with realignment.
# The features are those of <ali-dir> (MFCC + CMVN + deltas after a
# monophone system; LDA features if <ali-dir> has final.mat).
# Writes $dir/{tree,final.mdl,final.occs,ali.JOB.gz}, and logs under
# $dir/log/ (like_per_iter.txt: log-likelihood per frame by iteration).
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
num_iters=35      # number of EM iterations
max_iter_inc=25   # last iteration that increases the number of Gaussians
realign_iters="10 20 30"
beam=10
retry_beam=40
power=0.25        # exponent on occupancy when allocating Gaussians
cluster_thresh=-1 # leaf-merging threshold of build-tree (-1: the smallest split gain, as Kaldi)
sil_prob=0.5
max_fail_frac=0.1
delta_opts=       # add-deltas options; only for a new delta system
stage=-4
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 6 ]; then
  echo "Usage: steps/train_deltas.sh [options] <num-leaves> <tot-gauss> <data-dir> <lang-dir> <ali-dir> <exp-dir>"
  echo " e.g.: steps/train_deltas.sh --nj 2 300 3000 data/train data/lang exp/mono_ali exp/tri1"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --num-iters <n>          # number of EM iterations"
  echo "  --realign-iters '<its>'  # iterations that realign"
  echo "  --stage <stage>          # stage to start from"
  exit 1
fi

numleaves=$1
totgauss=$2
data=$3
lang=$4
alidir=$5
dir=$6

. steps/lib/gmm_common.sh
gmm_tri_setup
gmm_copy_feat_opts "$alidir" "$dir"
if [ -n "$delta_opts" ]; then echo "$delta_opts" > "$dir/delta_opts"; fi
feats=$(gmm_feats "$dir" "$sdata")

gmm_tree_stages

x=1
while [ "$x" -lt "$num_iters" ]; do
  echo "$0: training pass $x of $((num_iters - 1)) (logs: $dir/log/*.$x.*log)"
  if [ "$stage" -le "$x" ]; then
    if echo " $realign_iters " | grep -q " $x "; then
      echo "$0: aligning data"
      gmm_align_pass "$dir/$x.mdl" "align.$x" "$feats" "ark:| gzip -c > $dir/ali.JOB.gz"
    fi
    gmm_em_pass "$x" "$numgauss"
  fi
  [ "$x" -le "$max_iter_inc" ] && numgauss=$((numgauss + incgauss))
  x=$((x + 1))
done
gmm_finish "$x" "triphone system"
