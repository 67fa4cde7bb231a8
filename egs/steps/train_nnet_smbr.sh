#!/usr/bin/env bash
# Lattice-free sMBR sequence training of a cross-entropy network
# (nnet-train-smbr), data-parallel: each epoch, $nj jobs train one pass on
# their split of the data from the same model, nnet-average combines them,
# and a held-out pass logs the sMBR objective and frame accuracy.
# The denominator graph's phone n-gram comes from the training alignments
# (ali-to-phones); targets are their pdfs, resampled with ali-resample when
# --frame-rate is not the alignments' 100 fps.
# Writes $dir/nnet.iter{0..N}, final.nnet (a link to the last), curve.tsv
# (epoch, held-out sMBR objective %, held-out frame accuracy %) and logs
# under $dir/log/.  A rerun skips the epochs already finished.
set -euo pipefail

# Begin configuration section.
nj=2
cmd=utils/run.pl
num_iters=4
learn_rate=0.00001   # per utterance (cross-entropy: 0.008 per 256 frames)
acwt=0.1
lm_order=3
xent_regularize=0
silence_phones=      # colon-separated ids, left out of the accuracy
frame_rate=100       # frame rate of the features; alignments are at 100 fps
train_opts=          # any further nnet-train-smbr options
stage=0
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 6 ]; then
  echo "Usage: steps/train_nnet_smbr.sh [options] <train-data> <cv-data> <train-ali-dir> <cv-ali-dir> <nnet-in> <exp-dir>"
  echo " e.g.: steps/train_nnet_smbr.sh --nj 2 data/train_lmfb data/dev_lmfb exp/mono_ali exp/mono_ali_dev exp/nnet/final.nnet exp/nnet_smbr"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel training jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --num-iters <n>          # epochs"
  echo "  --learn-rate <r>         # per-utterance learning rate"
  echo "  --frame-rate <fps>       # feature frame rate (targets are resampled to it)"
  exit 1
fi

data=$1
cv=$2
ali=$3
cv_ali=$4
nnet_in=$5
dir=$6

for f in "$data/feats.scp" "$cv/feats.scp" "$ali/final.mdl" "$nnet_in"; do
  [ -f "$f" ] || { echo "$0: no such file $f" >&2; exit 1; }
done
ls "$ali"/ali.*.gz > /dev/null && ls "$cv_ali"/ali.*.gz > /dev/null ||
  { echo "$0: no ali.*.gz in $ali or $cv_ali" >&2; exit 1; }

mkdir -p "$dir/log"
mdl=$ali/final.mdl
resample=
if [ "$frame_rate" != 100 ]; then
  resample="ali-resample --in-rate=100 --out-rate=$frame_rate ark:- ark:- |"
fi
if [ "$stage" -le 0 ]; then
  # shellcheck disable=SC2086
  ali-to-phones "$mdl" "ark:gunzip -c $ali/ali.*.gz |" ark:"$dir/phones.ark" \
    2> "$dir/log/phones.log"
  for set in train cv; do
    src=$ali; [ "$set" = cv ] && src=$cv_ali
    eval "ali-to-pdf \"$mdl\" \"ark:gunzip -c $src/ali.*.gz |\" ark:- | \
      $resample copy-int-vector ark:- ark,t:\"$dir/pdf_$set.ark\"" \
      2> "$dir/log/pdf_$set.log"
  done
  # Prior counts from the training targets, shared by every job.
  num_pdfs=$(gmm-info "$mdl" | awk '/number of pdfs/ { print $4 }')
  awk -v n="$num_pdfs" '{ for (i = 2; i <= NF; i++) c[$i]++ }
    END { printf " ["; for (p = 0; p < n; p++) printf " %d", c[p]; print " ]" }' \
    "$dir/pdf_train.ark" > "$dir/pdf_counts.vec"
  [ -f "$dir/nnet.iter0" ] || cp "$nnet_in" "$dir/nnet.iter0"
fi

# The jobs' parts of feats.scp, contiguous and of about equal size, kept
# in $dir so that the data directory is only read.
total=$(wc -l < "$data/feats.scp")
[ "$total" -ge "$nj" ] || { echo "$0: fewer utterances than jobs" >&2; exit 1; }
rm -f "$dir"/feats.*.scp
awk -v n="$nj" -v t="$total" -v d="$dir" \
  '{ print > (d "/feats." (int((NR - 1) * n / t) + 1) ".scp") }' "$data/feats.scp"
opts="--acoustic-scale=$acwt --learn-rate=$learn_rate --lm-order=$lm_order \
  --xent-regularize=$xent_regularize --silence-phones=$silence_phones \
  --class-frame-counts=$dir/pdf_counts.vec $train_opts"

cv_pass() {  # <epoch>: held-out sMBR objective and frame accuracy
  local log=$dir/log/cv.$1.log
  if ! [ -f "$log" ] || ! grep -q 'Cross-validation' "$log"; then
    # shellcheck disable=SC2086
    $cmd "$log" nnet-train-smbr --cross-validate=true $opts "$mdl" \
      ark:"$dir/phones.ark" "$dir/nnet.iter$1" scp:"$cv/feats.scp" \
      ark:"$dir/pdf_cv.ark"
  fi
  sed -n 's/.*Cross-validation: sMBR objective \([0-9.e+-]*\)%.*frame accuracy \([0-9.e+-]*\)%.*/\1\t\2/p' "$log" |
    awk -v e="$1" '{ print e "\t" $0 }' >> "$dir/curve.tsv"
}

printf '# epoch\theldout-smbr%%\theldout-acc%%\n' > "$dir/curve.tsv"
cv_pass 0
for x in $(seq "$num_iters"); do
  if ! [ -f "$dir/nnet.iter$x" ]; then
    echo "$0: epoch $x of $num_iters"
    # shellcheck disable=SC2086
    $cmd JOB=1:"$nj" "$dir/log/train.$x.JOB.log" \
      nnet-train-smbr --num-iters=1 $opts "$mdl" ark:"$dir/phones.ark" \
        "$dir/nnet.iter$((x - 1))" scp:"$dir/feats.JOB.scp" \
        ark:"$dir/pdf_train.ark" "$dir/nnet.iter$x.JOB"
    models=()
    for j in $(seq "$nj"); do models+=("$dir/nnet.iter$x.$j"); done
    nnet-average "${models[@]}" "$dir/nnet.iter$x.avg" 2> "$dir/log/average.$x.log"
    mv "$dir/nnet.iter$x.avg" "$dir/nnet.iter$x"
    rm -f "${models[@]}"
  fi
  cv_pass "$x"
done
ln -sf "nnet.iter$num_iters" "$dir/final.nnet"
echo "$0: done; held-out curve in $dir/curve.tsv:"
cat "$dir/curve.tsv"
