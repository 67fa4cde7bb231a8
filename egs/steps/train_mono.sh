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

for f in "$data/feats.scp" "$data/text" "$lang/topo" "$lang/words.txt" \
         "$lang/phones/align_lexicon.int" "$lang/phones/optional_silence.int"; do
  [ -f "$f" ] || { echo "$0: no such file $f" >&2; exit 1; }
done

mkdir -p "$dir/log"
echo "$nj" > "$dir/num_jobs"
sdata=$data/split$nj
# Split by speaker (per-speaker CMVN needs whole speakers in each part).
if ! [ -d "$sdata" ] || [ "$data/feats.scp" -nt "$sdata" ]; then
  utils/split_data.sh --per-spk true "$data" "$nj"
fi

# The feature pipeline, saved for align_si.sh.
echo "$cmvn_opts" > "$dir/cmvn_opts"
echo "$delta_opts" > "$dir/delta_opts"
if [ -f "$data/cmvn.scp" ]; then
  base="apply-cmvn $cmvn_opts --utt2spk=ark:$sdata/JOB/utt2spk scp:$sdata/JOB/cmvn.scp scp:$sdata/JOB/feats.scp ark:- |"
  echo true > "$dir/use_cmvn"
else
  base=
  echo false > "$dir/use_cmvn"
fi
if $deltas; then
  echo delta > "$dir/feat_type"
  if [ -n "$base" ]; then
    feats="ark,s,cs:$base add-deltas $delta_opts ark:- ark:- |"
  else
    feats="ark,s,cs:add-deltas $delta_opts scp:$sdata/JOB/feats.scp ark:- |"
  fi
else
  echo raw > "$dir/feat_type"
  if [ -n "$base" ]; then feats="ark,s,cs:$base"; else feats="scp:$sdata/JOB/feats.scp"; fi
fi
example_feats=${feats//JOB/1}
sil=$(cat "$lang/phones/optional_silence.int")
graph_opts="--optional-silence=$sil --sil-prob=$sil_prob"
lex=$lang/phones/align_lexicon.int
cp "$lang/phones/optional_silence.int" "$dir/" 2>/dev/null || true

if [ "$stage" -le -3 ]; then
  echo "$0: initializing monophone system."
  feat_dim=$(feat-to-dim "$example_feats" -)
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
  oov=-1
  [ -f "$lang/oov.int" ] && oov=$(cat "$lang/oov.int")
  for n in $(seq "$nj"); do
    awk -v oov="$oov" 'NR == FNR { id[$1] = $2; next }
      { printf "%s", $1; for (i = 2; i <= NF; i++) printf " %s", ($i in id) ? id[$i] : oov; print "" }' \
      "$lang/words.txt" "$sdata/$n/text" > "$dir/text.$n.int"
  done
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

# Average log-likelihood per frame of each iteration, from the acc logs
# (frame-weighted over jobs).
for f in "$dir"/log/acc.*.1.log; do
  it=${f##*/acc.}; it=${it%%.*}
  cat "$dir"/log/acc."$it".*.log | awk -v it="$it" '
    /Overall avg like per frame/ { for (i = 1; i <= NF; i++) if ($i == "=") l = $(i + 1);
                                   for (i = 1; i <= NF; i++) if ($i == "over") n = $(i + 1);
                                   s += l * n; c += n }
    END { if (c > 0) printf "%d %.6f %d\n", it, s / c, c }'
done | sort -n > "$dir/log/like_per_iter.txt"
echo "$0: average log-likelihood per frame by iteration (iteration like frames):"
cat "$dir/log/like_per_iter.txt"
echo "$0: done training monophone system in $dir"
