#!/usr/bin/env bash
# Tied-state triphones on LDA+MLLT features (Kaldi's
# steps/train_lda_mllt.sh): the CMVN-normalised static features of
# <ali-dir>, spliced over +-3 frames, reduced to --dim by LDA estimated on
# the pdfs of <ali-dir>'s alignments (silence frames weighted by
# --silence-weight); a new tree on those features; then EM in which the
# iterations of --mllt-iters estimate an MLLT (semi-tied covariance)
# transform, apply it to the model's means and compose it with the
# feature transform.
# Writes $dir/{tree,final.mdl,final.mat,ali.JOB.gz,...}, logs in $dir/log/.
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
num_iters=35
max_iter_inc=25
realign_iters="10 20 30"
mllt_iters="2 4 6 12"
splice_opts="--left-context=3 --right-context=3"
dim=40            # LDA output dimension
silence_weight=0.0 # weight of silence frames in the LDA and MLLT statistics
beam=10
retry_beam=40
power=0.25
cluster_thresh=-1 # leaf-merging threshold of build-tree (-1: the smallest split gain, as Kaldi)
sil_prob=0.5
max_fail_frac=0.1
stage=-5
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 6 ]; then
  echo "Usage: steps/train_lda_mllt.sh [options] <num-leaves> <tot-gauss> <data-dir> <lang-dir> <ali-dir> <exp-dir>"
  echo " e.g.: steps/train_lda_mllt.sh --nj 2 500 5000 data/train data/lang exp/tri1_ali exp/tri2"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --dim <dim>              # LDA output dimension"
  echo "  --splice-opts '<opts>'   # context of the spliced features"
  echo "  --mllt-iters '<its>'     # iterations that update the MLLT transform"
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
gmm_tri_setup "$lang/phones/silence.csl"
# CMVN as in <ali-dir>; its deltas (or earlier LDA) are replaced by splicing.
for f in cmvn_opts use_cmvn; do
  if [ -f "$alidir/$f" ]; then cp "$alidir/$f" "$dir/"; fi
done
echo lda > "$dir/feat_type"
echo "$splice_opts" > "$dir/splice_opts"
silphones=$(cat "$lang/phones/silence.csl")
sil_opts="--silence-phones=$silphones --silence-weight=$silence_weight"
splicedfeats=$(gmm_feats "$dir" "$sdata" none)

if [ "$stage" -le -5 ]; then
  echo "$0: accumulating LDA statistics (logs: $dir/log/lda_acc.*.log)"
  $cmd JOB=1:"$nj" "$dir/log/lda_acc.JOB.log" \
    acc-lda --max-fail-frac="$max_fail_frac" $sil_opts "$alidir/final.mdl" "$splicedfeats" \
      "$(gmm_ali_rspec "$alidir")" "$dir/lda.JOB.acc"
  echo "$0: estimating LDA to $dim dimensions (log: $dir/log/lda_est.log)"
  $cmd "$dir/log/lda_est.log" est-lda --dim="$dim" "$dir/0.mat" "$dir"/lda.*.acc
  rm "$dir"/lda.*.acc
fi
cur_lda_iter=0
feats=$(gmm_feats "$dir" "$sdata" "$dir/0.mat")

gmm_tree_stages

x=1
while [ "$x" -lt "$num_iters" ]; do
  echo "$0: training pass $x of $((num_iters - 1)) (logs: $dir/log/*.$x.*log)"
  if echo " $mllt_iters " | grep -q " $x "; then
    # A restart from a later stage picks up the transform of this iteration.
    if [ "$stage" -gt "$x" ] && [ -f "$dir/$x.mat" ]; then
      cur_lda_iter=$x
      feats=$(gmm_feats "$dir" "$sdata" "$dir/$x.mat")
    fi
  fi
  if [ "$stage" -le "$x" ]; then
    if echo " $realign_iters " | grep -q " $x "; then
      echo "$0: aligning data"
      gmm_align_pass "$dir/$x.mdl" "align.$x" "$feats" "ark:| gzip -c > $dir/ali.JOB.gz"
    fi
    if echo " $mllt_iters " | grep -q " $x "; then
      echo "$0: estimating MLLT (logs: $dir/log/macc.$x.*.log, mupdate.$x.log)"
      $cmd JOB=1:"$nj" "$dir/log/macc.$x.JOB.log" \
        gmm-acc-mllt --max-fail-frac="$max_fail_frac" $sil_opts "$dir/$x.mdl" "$feats" "$(gmm_ali_rspec "$dir")" "$dir/$x.JOB.macc"
      $cmd "$dir/log/mupdate.$x.log" est-mllt "$dir/$x.mat.new" "$dir"/$x.*.macc
      $cmd "$dir/log/transform_means.$x.log" \
        gmm-transform-means "$dir/$x.mat.new" "$dir/$x.mdl" "$dir/$x.mdl"
      $cmd "$dir/log/compose.$x.log" \
        compose-transforms "$dir/$x.mat.new" "$dir/$cur_lda_iter.mat" "$dir/$x.mat"
      rm "$dir"/$x.*.macc "$dir/$x.mat.new"
      cur_lda_iter=$x
      feats=$(gmm_feats "$dir" "$sdata" "$dir/$x.mat")
    fi
    gmm_em_pass "$x" "$numgauss"
  fi
  [ "$x" -le "$max_iter_inc" ] && numgauss=$((numgauss + incgauss))
  x=$((x + 1))
done
( cd "$dir" && rm -f final.mat && ln -s "$cur_lda_iter.mat" final.mat )
gmm_finish "$x" "LDA+MLLT system (final.mat: $cur_lda_iter.mat)"
