#!/usr/bin/env bash
# Aligns a data directory with a speaker-adapted (SAT) system (Kaldi's
# steps/align_fmllr.sh): a first pass with the speaker-independent
# alignment model (final.alimdl, or final.mdl if there is none) on the
# unadapted features, per-speaker fMLLR transforms estimated with final.mdl
# from that alignment, a second alignment on the adapted features, and the
# transforms re-estimated from it (composed with the first ones).
# Writes <align-dir>/{ali.JOB.gz,trans.JOB,final.mdl,tree,...} and logs under
# <align-dir>/log/; train_sat.sh and the DNN steps read those.
set -euo pipefail

# Begin configuration section.
nj=4
cmd=utils/run.pl
scale_opts="--transition-scale=1.0 --acoustic-scale=0.1 --self-loop-scale=0.1"
beam=10
retry_beam=40
fmllr_opts="--fmllr-update-type=full"
silence_weight=0.0
sil_prob=0.5
max_fail_frac=0.1
stage=0
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 4 ]; then
  echo "Usage: steps/align_fmllr.sh [options] <data-dir> <lang-dir> <src-dir> <align-dir>"
  echo " e.g.: steps/align_fmllr.sh --nj 2 data/train data/lang exp/tri3 exp/tri3_ali"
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
gmm_check_files "$0" "$data/feats.scp" "$data/text" "$data/spk2utt" "$lang/words.txt" \
  "$srcdir/final.mdl" "$srcdir/tree" "$lang/phones/align_lexicon.int" \
  "$lang/phones/optional_silence.int" "$lang/phones/silence.csl"

mkdir -p "$dir/log"
echo "$nj" > "$dir/num_jobs"
sdata=$data/split$nj
gmm_split_data "$data" "$nj"
cp "$srcdir/tree" "$dir/"
cp -L "$srcdir/final.mdl" "$dir/final.mdl"
alimdl=$dir/final.mdl
if [ -f "$srcdir/final.alimdl" ]; then
  cp -L "$srcdir/final.alimdl" "$dir/final.alimdl"
  alimdl=$dir/final.alimdl
fi
gmm_copy_feat_opts "$srcdir" "$dir"
sifeats=$(gmm_feats "$dir" "$sdata")
feats=$(gmm_add_fmllr "$sifeats" "$sdata" "$dir")
fmllr_opts="$fmllr_opts --silence-phones=$(cat "$lang/phones/silence.csl") --silence-weight=$silence_weight"

if [ "$stage" -le 0 ]; then
  gmm_text_int "$lang" "$sdata" "$nj" "$dir"
  echo "$0: aligning $data with the speaker-independent model $alimdl (logs: $dir/log/align_pass1.*.log)"
  gmm_align_pass "$alimdl" align_pass1 "$sifeats" "ark:| gzip -c > $dir/pre_ali.JOB.gz"
fi
if [ "$stage" -le 1 ]; then
  echo "$0: estimating fMLLR transforms (logs: $dir/log/fmllr.1.*.log)"
  # shellcheck disable=SC2086
  $cmd JOB=1:"$nj" "$dir/log/fmllr.1.JOB.log" \
    gmm-est-fmllr $fmllr_opts --max-fail-frac="$max_fail_frac" --spk2utt=ark:"$sdata/JOB/spk2utt" "$dir/final.mdl" \
      "$sifeats" "ark:gunzip -c $dir/pre_ali.JOB.gz |" "ark:$dir/trans.JOB"
fi
if [ "$stage" -le 2 ]; then
  echo "$0: aligning the adapted features with $dir/final.mdl (logs: $dir/log/align_pass2.*.log)"
  gmm_align_pass "$dir/final.mdl" align_pass2 "$feats" "ark:| gzip -c > $dir/ali.JOB.gz"
fi
if [ "$stage" -le 3 ]; then
  echo "$0: re-estimating fMLLR transforms (logs: $dir/log/fmllr.2.*.log)"
  gmm_update_fmllr "$dir/final.mdl" fmllr.2
  rm -f "$dir"/pre_ali.*.gz
fi
echo "$0: done aligning data in $dir."
