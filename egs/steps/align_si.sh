#!/usr/bin/env bash
# Aligns a data directory with a speaker-independent GMM-HMM (Kaldi's
# steps/align_si.sh): the model, tree and feature options of <src-dir>,
# graphs built inside gmm-align from the lexicon and transcripts.
# Writes <align-dir>/ali.JOB.gz, final.mdl, tree, num_jobs and logs under
# <align-dir>/log/.
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
beam=10
retry_beam=40
sil_prob=0.5
max_fail_frac=0.1
stage=0
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 4 ]; then
  echo "Usage: steps/align_si.sh [options] <data-dir> <lang-dir> <src-dir> <align-dir>"
  echo " e.g.: steps/align_si.sh --nj 2 --cmd utils/run.pl data/train data/lang exp/mono exp/mono_ali"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --beam <beam>            # alignment beam (retried with --retry-beam)"
  exit 1
fi

data=$1
lang=$2
srcdir=$3
dir=$4

. steps/lib/gmm_common.sh
gmm_check_files "$0" "$data/feats.scp" "$data/text" "$lang/words.txt" "$srcdir/final.mdl" \
  "$srcdir/tree" "$lang/phones/align_lexicon.int" "$lang/phones/optional_silence.int"

mkdir -p "$dir/log"
echo "$nj" > "$dir/num_jobs"
sdata=$data/split$nj
gmm_split_data "$data" "$nj"

cp "$srcdir/tree" "$dir/"
cp -L "$srcdir/final.mdl" "$dir/final.mdl"
gmm_copy_feat_opts "$srcdir" "$dir"
feats=$(gmm_feats "$dir" "$sdata")

sil=$(cat "$lang/phones/optional_silence.int")
if [ "$stage" -le 0 ]; then
  gmm_text_int "$lang" "$sdata" "$nj" "$dir"
  echo "$0: aligning data in $data using model from $srcdir, putting alignments in $dir"
  $cmd JOB=1:"$nj" "$dir/log/align.JOB.log" \
    gmm-align $scale_opts --optional-silence=$sil --sil-prob=$sil_prob \
      --beam=$beam --retry-beam=$retry_beam --max-fail-frac=$max_fail_frac \
      "$dir/tree" "$dir/final.mdl" "$lang/phones/align_lexicon.int" "$feats" \
      "ark:$dir/text.JOB.int" "ark,t:| gzip -c > $dir/ali.JOB.gz"
fi
echo "$0: done aligning data."
