#!/usr/bin/env bash
# Flat-start monophone GMM-HMM training (Kaldi's steps/train_mono.sh).
#
# The graphs are built inside align-equal and gmm-align from the lexicon
# (lang/phones/align_lexicon.int) and integer transcripts, so there is no
# compile-train-graphs stage; stage -2 writes the transcripts.
# Writes $dir/{0..N}.mdl, final.mdl, tree, final.occs, ali.JOB.gz, and logs
# under $dir/log/ (the average log-likelihood per frame of every iteration
# is summarised in $dir/log/like_per_iter.txt).
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
num_iters=40      # number of training iterations
max_iter_inc=30   # last iteration that increases the number of Gaussians
totgauss=1000     # target number of Gaussians
realign_iters="1 2 3 4 5 6 7 8 9 10 12 14 16 18 20 23 26 29 32 35 38"
power=0.25        # exponent on occupancy when allocating Gaussians
beam=6            # first realignment; 10 afterwards, as in Kaldi
sil_prob=0.5      # probability of the optional silence between words
cmvn_opts=        # options of apply-cmvn (used if $data/cmvn.scp exists)
delta_opts=       # options of add-deltas
deltas=true       # false: train on the features as they are (no add-deltas)
max_fail_frac=0.1 # fraction of utterances that may fail to align
stage=-4
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 3 ]; then
  echo "Usage: steps/train_mono.sh [options] <data-dir> <lang-dir> <exp-dir>"
  echo " e.g.: steps/train_mono.sh --nj 2 --cmd utils/run.pl data/train data/lang exp/mono"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --totgauss <n>           # target number of Gaussians"
  echo "  --num-iters <n>          # number of iterations"
  echo "  --stage <stage>          # stage to start from"
  exit 1
fi

data=$1
lang=$2
dir=$3

. steps/lib/gmm_common.sh
gmm_check_files "$0" "$data/feats.scp" "$data/text" "$lang/topo" "$lang/words.txt" \
  "$lang/phones/align_lexicon.int" "$lang/phones/optional_silence.int"

mkdir -p "$dir/log"
echo "$nj" > "$dir/num_jobs"
sdata=$data/split$nj
gmm_split_data "$data" "$nj"

# The feature pipeline, saved for the steps that use this model.
echo "$cmvn_opts" > "$dir/cmvn_opts"
echo "$delta_opts" > "$dir/delta_opts"
if [ -f "$data/cmvn.scp" ]; then echo true > "$dir/use_cmvn"; else echo false > "$dir/use_cmvn"; fi
if $deltas; then echo delta > "$dir/feat_type"; else echo raw > "$dir/feat_type"; fi
feats=$(gmm_feats "$dir" "$sdata")
example_feats=${feats//JOB/1}
sil=$(cat "$lang/phones/optional_silence.int")
graph_opts="--optional-silence=$sil --sil-prob=$sil_prob"
lex=$lang/phones/align_lexicon.int
cp "$lang/phones/optional_silence.int" "$dir/" 2>/dev/null || true

if [ "$stage" -le -3 ]; then
  echo "$0: initializing monophone system."
  # One utterance is enough for the dimension; feat-to-dim stops reading
  # after it, so a pipe over a whole split would end in a broken pipe.
  head -n 1 "$sdata/1/feats.scp" > "$dir/example_feats.scp"
  feat_dim=$(feat-to-dim "${example_feats//$sdata\/1\/feats.scp/$dir/example_feats.scp}" -)
  shared=
  [ -f "$lang/phones/sets.int" ] && shared="--shared-phones=$lang/phones/sets.int"
  $cmd "$dir/log/init.log" \
    gmm-init-mono $shared "--train-feats=$example_feats" "$lang/topo" "$feat_dim" \
      "$dir/0.mdl" "$dir/tree"
fi

numgauss=$(gmm-info "$dir/0.mdl" 2>/dev/null | awk '/gaussians/ {print $NF}')
incgauss=$(( (totgauss - numgauss) / max_iter_inc ))

if [ "$stage" -le -2 ]; then
  echo "$0: writing integer transcripts (unknown words map to $lang/oov.int)."
  gmm_text_int "$lang" "$sdata" "$nj" "$dir"
fi

if [ "$stage" -le -1 ]; then
  echo "$0: aligning data equally (pass 0)"
  $cmd JOB=1:"$nj" "$dir/log/align.0.JOB.log" \
    align-equal --max-fail-frac=$max_fail_frac "$dir/tree" "$dir/0.mdl" "$lex" "$feats" \
      "ark:$dir/text.JOB.int" ark:- \| \
    gmm-acc-stats-ali --max-fail-frac=$max_fail_frac --binary=true "$dir/0.mdl" "$feats" \
      ark:- "$dir/0.JOB.acc"
fi

# In the first iteration Gaussians with little data are still updated.
if [ "$stage" -le 0 ]; then
  $cmd "$dir/log/update.0.log" \
    gmm-est --min-gaussian-occupancy=3 --mix-up=$numgauss --power=$power \
      "$dir/0.mdl" "gmm-sum-accs - $dir/0.*.acc |" "$dir/1.mdl"
  rm "$dir"/0.*.acc
fi

x=1
while [ "$x" -lt "$num_iters" ]; do
  echo "$0: pass $x"
  if [ "$stage" -le "$x" ]; then
    if echo " $realign_iters " | grep -q " $x "; then
      echo "$0: aligning data"
      $cmd JOB=1:"$nj" "$dir/log/align.$x.JOB.log" \
        gmm-align $scale_opts $graph_opts --beam=$beam --retry-beam=$((beam * 4)) \
          --max-fail-frac=$max_fail_frac "$dir/tree" "$dir/$x.mdl" "$lex" "$feats" \
          "ark:$dir/text.JOB.int" "ark,t:| gzip -c > $dir/ali.JOB.gz"
    fi
    $cmd JOB=1:"$nj" "$dir/log/acc.$x.JOB.log" \
      gmm-acc-stats-ali --max-fail-frac=$max_fail_frac "$dir/$x.mdl" "$feats" \
        "ark:gunzip -c $dir/ali.JOB.gz |" "$dir/$x.JOB.acc"
    $cmd "$dir/log/update.$x.log" \
      gmm-est --write-occs="$dir/$((x + 1)).occs" --mix-up=$numgauss --power=$power \
        "$dir/$x.mdl" "gmm-sum-accs - $dir/$x.*.acc |" "$dir/$((x + 1)).mdl"
    rm -f "$dir/$x.mdl" "$dir"/$x.*.acc "$dir/$x.occs"
  fi
  [ "$x" -le "$max_iter_inc" ] && numgauss=$((numgauss + incgauss))
  beam=10
  x=$((x + 1))
done

( cd "$dir" && rm -f final.mdl final.occs && ln -s "$x.mdl" final.mdl && ln -s "$x.occs" final.occs )

gmm_like_per_iter "$dir"
echo "$0: done training monophone system in $dir"
