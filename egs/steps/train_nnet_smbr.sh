#!/usr/bin/env bash
# Lattice-free sMBR sequence training of a cross-entropy network
# (nnet-train-smbr), data-parallel: each epoch, $nj jobs train one pass on
# their part of the training utterances from the same model, nnet-average
# combines them (weighted by frames), and a held-out pass logs the sMBR
# objective and the frame accuracy.
# <ce-dir> is a cross-entropy directory as steps/train_nnet.sh writes it:
# final.nnet, final.mdl, pdf.ark (pdf targets at the network's frame rate),
# pdf_counts (the prior), data/tr/feats.scp and data/cv/feats.scp.
# <ali-dir> holds the 100 fps alignments (ali.*.gz): the phone n-gram of the
# denominator graph is estimated from the phones of the training utterances
# (ali-to-phones), which resampled alignments could cut.
# Writes <exp-dir>/nnet.iter{0..N}, final.nnet (the last), curve.tsv (epoch,
# held-out sMBR objective %, held-out frame accuracy %, training sMBR
# objective %), the jobs' reports report.<epoch>.<job> (nnet-train-smbr
# --one-epoch --epoch-report: objective, frames) and logs under
# <exp-dir>/log/.  A rerun skips the epochs already finished; <ce-dir> and
# <ali-dir> are only read.
set -euo pipefail

# Begin configuration section.
nj=2
cmd=utils/run.pl
num_iters=4
learn_rate=0.00001   # per utterance (cross-entropy: 0.0002 per 256 frames)
acwt=0.1
lm_order=3
xent_regularize=0
silence_phones=      # colon-separated ids, left out of the accuracy
num_threads=1
train_opts=          # any further nnet-train-smbr options
stage=0
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh

if [ $# -ne 3 ]; then
  echo "Usage: steps/train_nnet_smbr.sh [options] <ce-dir> <ali-dir> <exp-dir>"
  echo " e.g.: steps/train_nnet_smbr.sh --nj 2 exp/dnn60 exp/mono_ali exp/dnn60_smbr"
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                # number of parallel training jobs"
  echo "  --cmd <cmd>              # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --num-iters <n>          # epochs"
  echo "  --learn-rate <r>         # per-utterance learning rate"
  echo "  --lm-order <n>           # order of the phone n-gram"
  echo "  --silence-phones <list>  # phones left out of the accuracy, e.g. 1"
  exit 1
fi

ce=$1
ali=$2
dir=$3

err() { echo "$0: $*" >&2; exit 1; }
for f in "$ce/final.nnet" "$ce/final.mdl" "$ce/pdf.ark" "$ce/pdf_counts" \
         "$ce/data/tr/feats.scp" "$ce/data/cv/feats.scp"; do
  [ -f "$f" ] || err "no such file $f"
done
ls "$ali"/ali.*.gz > /dev/null 2>&1 || err "no alignments $ali/ali.*.gz"
[[ "$nj" =~ ^[1-9][0-9]*$ ]] || err "--nj must be a positive integer, got '$nj'"

mkdir -p "$dir/log"
mdl=$ce/final.mdl
tr_scp=$ce/data/tr/feats.scp
if [ "$stage" -le 0 ]; then
  # Phones of the training utterances only: no held-out speaker in the LM.
  awk '{ print $1 }' "$tr_scp" > "$dir/tr_utts"
  $cmd "$dir/log/phones.log" \
    ali-to-phones "$ali/final.mdl" "ark:gunzip -c $ali/ali.*.gz |" ark,t:- \| \
    utils/filter_scp.pl "$dir/tr_utts" \> "$dir/phones.ark"
  [ -s "$dir/phones.ark" ] || err "no phone sequences for the training utterances"
  [ -f "$dir/nnet.iter0" ] || cp "$ce/final.nnet" "$dir/nnet.iter0"
fi

# The jobs' parts of the training utterances, contiguous, about equal.
total=$(wc -l < "$tr_scp")
[ "$total" -ge "$nj" ] || err "fewer training utterances than jobs"
rm -f "$dir"/feats.*.scp
awk -v n="$nj" -v t="$total" -v d="$dir" \
  '{ print > (d "/feats." (int((NR - 1) * n / t) + 1) ".scp") }' "$tr_scp"
opts="--acoustic-scale=$acwt --lm-order=$lm_order \
  --xent-regularize=$xent_regularize --silence-phones=$silence_phones \
  --class-frame-counts=$ce/pdf_counts --num-threads=$num_threads $train_opts"
common=("$mdl" "ark:$dir/phones.ark")

cv_pass() {  # <epoch>: held-out sMBR objective and frame accuracy
  local log=$dir/log/cv.$1.log
  if ! [ -f "$log" ] || ! grep -q 'Cross-validation' "$log"; then
    # shellcheck disable=SC2086
    $cmd "$log" nnet-train-smbr --cross-validate=true $opts "${common[@]}" \
      "$dir/nnet.iter$1" "scp:$ce/data/cv/feats.scp" "ark:$ce/pdf.ark"
  fi
  sed -n 's/.*Cross-validation: sMBR objective \([0-9.e+-]*\)%.*frame accuracy \([0-9.e+-]*\)%.*/\1 \2/p' "$log"
}
train_smbr() {  # <epoch>: frame-weighted training objective of the jobs' reports
  for j in $(seq "$nj"); do
    [ -f "$dir/report.$1.$j" ] || { echo "-"; return; }
  done
  for j in $(seq "$nj"); do
    awk '{ v[$1] = $2 } END { print v["objective"], v["frames"] }' "$dir/report.$1.$j"
  done | awk '{ s += $1 * $2; f += $2 } END { if (f > 0) printf "%.6g\n", s / f; else print "-" }'
}

printf '# epoch\theldout-smbr%%\theldout-acc%%\ttrain-smbr%%\n' > "$dir/curve.tsv"
read -r obj acc <<< "$(cv_pass 0)"
printf '0\t%s\t%s\t-\n' "$obj" "$acc" >> "$dir/curve.tsv"
for x in $(seq "$num_iters"); do
  if ! [ -f "$dir/nnet.iter$x" ]; then
    echo "$0: epoch $x of $num_iters, $nj jobs (logs: $dir/log/train.$x.JOB.log)"
    rm -f "$dir"/nnet.iter"$x".* "$dir"/report."$x".* "$dir/log/cv.$x.log"  # a retrained epoch is re-scored
    # shellcheck disable=SC2086
    $cmd JOB=1:"$nj" "$dir/log/train.$x.JOB.log" \
      nnet-train-smbr --one-epoch=true --epoch-report="$dir/report.$x.JOB" \
        --learn-rate="$learn_rate" $opts "${common[@]}" \
        "$dir/nnet.iter$((x - 1))" "scp:$dir/feats.JOB.scp" "ark:$ce/pdf.ark" \
        "$dir/nnet.iter$x.JOB"
    models=()
    for j in $(seq "$nj"); do models+=("$dir/nnet.iter$x.$j"); done
    # The frames of each part weight its model.
    weights=$(for j in $(seq "$nj"); do awk '$1 == "frames" { print $2 }' "$dir/report.$x.$j"; done | paste -sd, -)
    $cmd "$dir/log/average.$x.log" nnet-average --weights="$weights" "${models[@]}" \
      "$dir/nnet.iter$x.avg"
    mv "$dir/nnet.iter$x.avg" "$dir/nnet.iter$x"
    rm -f "${models[@]}"
  fi
  read -r obj acc <<< "$(cv_pass "$x")"
  printf '%s\t%s\t%s\t%s\n' "$x" "$obj" "$acc" "$(train_smbr "$x")" >> "$dir/curve.tsv"
  echo "$0: epoch $x: held-out sMBR objective $obj%, frame accuracy $acc%"
done
cp "$dir/nnet.iter$num_iters" "$dir/final.nnet"
echo "$0: done; $dir/curve.tsv:"
cat "$dir/curve.tsv"
