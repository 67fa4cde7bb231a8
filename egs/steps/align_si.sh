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

for f in "$data/feats.scp" "$data/text" "$lang/words.txt" "$srcdir/final.mdl" \
         "$srcdir/tree" "$lang/phones/align_lexicon.int" \
         "$lang/phones/optional_silence.int"; do
  [ -f "$f" ] || { echo "$0: no such file $f" >&2; exit 1; }
done

mkdir -p "$dir/log"
echo "$nj" > "$dir/num_jobs"
sdata=$data/split$nj
# Split by speaker (per-speaker CMVN needs whole speakers in each part).
if ! [ -d "$sdata" ] || [ "$data/feats.scp" -nt "$sdata" ]; then
  utils/split_data.sh --per-spk true "$data" "$nj"
fi

cp "$srcdir/tree" "$dir/"
cp -L "$srcdir/final.mdl" "$dir/final.mdl"
for f in cmvn_opts delta_opts feat_type use_cmvn; do
  [ -f "$srcdir/$f" ] && cp "$srcdir/$f" "$dir/"
done
cmvn_opts=$(cat "$dir/cmvn_opts" 2>/dev/null || true)
delta_opts=$(cat "$dir/delta_opts" 2>/dev/null || true)
feat_type=$(cat "$dir/feat_type" 2>/dev/null || echo delta)
use_cmvn=$(cat "$dir/use_cmvn" 2>/dev/null || echo true)
if $use_cmvn && [ ! -f "$data/cmvn.scp" ]; then
  echo "$0: the model was trained with CMVN but $data/cmvn.scp does not exist" >&2
  exit 1
fi
base=
$use_cmvn && base="apply-cmvn $cmvn_opts --utt2spk=ark:$sdata/JOB/utt2spk scp:$sdata/JOB/cmvn.scp scp:$sdata/JOB/feats.scp ark:- |"
case "$feat_type" in
  delta)
    if [ -n "$base" ]; then
      feats="ark,s,cs:$base add-deltas $delta_opts ark:- ark:- |"
    else
      feats="ark,s,cs:add-deltas $delta_opts scp:$sdata/JOB/feats.scp ark:- |"
    fi ;;
  raw)
    if [ -n "$base" ]; then feats="ark,s,cs:$base"; else feats="scp:$sdata/JOB/feats.scp"; fi ;;
  *) echo "$0: feature type $feat_type is not supported" >&2; exit 1 ;;
esac

sil=$(cat "$lang/phones/optional_silence.int")
oov=-1
[ -f "$lang/oov.int" ] && oov=$(cat "$lang/oov.int")
if [ "$stage" -le 0 ]; then
  for n in $(seq "$nj"); do
    awk -v oov="$oov" 'NR == FNR { id[$1] = $2; next }
      { printf "%s", $1; for (i = 2; i <= NF; i++) printf " %s", ($i in id) ? id[$i] : oov; print "" }' \
      "$lang/words.txt" "$sdata/$n/text" > "$dir/text.$n.int"
  done
  echo "$0: aligning data in $data using model from $srcdir, putting alignments in $dir"
  $cmd JOB=1:"$nj" "$dir/log/align.JOB.log" \
    gmm-align $scale_opts --optional-silence=$sil --sil-prob=$sil_prob \
      --beam=$beam --retry-beam=$retry_beam --max-fail-frac=$max_fail_frac \
      "$dir/tree" "$dir/final.mdl" "$lang/phones/align_lexicon.int" "$feats" \
      "ark:$dir/text.JOB.int" "ark,t:| gzip -c > $dir/ali.JOB.gz"
fi
echo "$0: done aligning data."
