#!/usr/bin/env bash
# Speaker-adaptive training (Kaldi's steps/train_sat.sh): tied-state
# triphones on fMLLR-adapted features. The speaker-independent features are
# those of <ali-dir> (LDA+MLLT normally); per-speaker full fMLLR transforms
# come from <ali-dir> (trans.JOB, as align_fmllr.sh writes) or are estimated
# here from its alignments; a new tree on the adapted features; EM in which
# the iterations of --fmllr-iters re-estimate the transforms (composed with
# the previous ones). Finally a speaker-independent alignment model
# final.alimdl (same tree, statistics of the unadapted features on the
# final alignments) for the first pass of align_fmllr.sh.
# Writes $dir/{tree,final.mdl,final.alimdl,final.mat,trans.JOB,ali.JOB.gz},
# logs in $dir/log/.
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
num_iters=35
max_iter_inc=25
realign_iters="10 20 30"
fmllr_iters="2 4 6 12"
fmllr_opts="--fmllr-update-type=full"
silence_weight=0.0 # weight of silence frames in the fMLLR statistics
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
  echo "Usage: steps/train_sat.sh [options] <num-leaves> <tot-gauss> <data-dir> <lang-dir> <ali-dir> <exp-dir>"
  echo " e.g.: steps/train_sat.sh --nj 2 500 5000 data/train data/lang exp/tri2_ali exp/tri3"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --fmllr-iters '<its>'    # iterations that re-estimate the speaker transforms"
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
gmm_tri_setup "$data/spk2utt" "$lang/phones/silence.csl"
gmm_copy_feat_opts "$alidir" "$dir"
sifeats=$(gmm_feats "$dir" "$sdata")
feats=$(gmm_add_fmllr "$sifeats" "$sdata" "$dir")
silphones=$(cat "$lang/phones/silence.csl")
fmllr_opts="$fmllr_opts --silence-phones=$silphones --silence-weight=$silence_weight"

if [ "$stage" -le -5 ]; then
  if [ -f "$alidir/trans.1" ]; then
    echo "$0: using the fMLLR transforms of $alidir"
    for n in $(seq "$nj"); do cp "$alidir/trans.$n" "$dir/trans.$n"; done
  else
    echo "$0: estimating fMLLR transforms from the alignments of $alidir (logs: $dir/log/fmllr.0.*.log)"
    # shellcheck disable=SC2086
    $cmd JOB=1:"$nj" "$dir/log/fmllr.0.JOB.log" \
      gmm-est-fmllr $fmllr_opts --max-fail-frac="$max_fail_frac" --spk2utt=ark:"$sdata/JOB/spk2utt" "$alidir/final.mdl" \
        "$sifeats" "$(gmm_ali_rspec "$alidir")" "ark:$dir/trans.JOB"
  fi
fi

gmm_tree_stages

x=1
while [ "$x" -lt "$num_iters" ]; do
  echo "$0: training pass $x of $((num_iters - 1)) (logs: $dir/log/*.$x.*log)"
  if [ "$stage" -le "$x" ]; then
    if echo " $realign_iters " | grep -q " $x "; then
      echo "$0: aligning data"
      gmm_align_pass "$dir/$x.mdl" "align.$x" "$feats" "ark:| gzip -c > $dir/ali.JOB.gz"
    fi
    if echo " $fmllr_iters " | grep -q " $x "; then
      echo "$0: re-estimating fMLLR transforms (logs: $dir/log/fmllr.$x.*.log)"
      gmm_update_fmllr "$dir/$x.mdl" "fmllr.$x"
    fi
    gmm_em_pass "$x" "$numgauss"
  fi
  [ "$x" -le "$max_iter_inc" ] && numgauss=$((numgauss + incgauss))
  x=$((x + 1))
done

if [ "$stage" -le "$x" ]; then
  # The alignment model: the final model's structure re-estimated on the
  # speaker-independent features with the final (adapted) alignments.
  echo "$0: estimating the speaker-independent alignment model (logs: $dir/log/acc_alimdl.*.log, est_alimdl.log)"
  $cmd JOB=1:"$nj" "$dir/log/acc_alimdl.JOB.log" \
    gmm-acc-stats-ali --max-fail-frac="$max_fail_frac" "$dir/$x.mdl" "$sifeats" \
      "$(gmm_ali_rspec "$dir")" "$dir/$x.JOB.aliacc"
  $cmd "$dir/log/est_alimdl.log" \
    gmm-est "$dir/$x.mdl" "gmm-sum-accs - $dir/$x.*.aliacc |" "$dir/$x.alimdl"
  rm "$dir"/$x.*.aliacc
fi
( cd "$dir" && rm -f final.alimdl && ln -s "$x.alimdl" final.alimdl )
gmm_finish "$x" "speaker-adapted system"
