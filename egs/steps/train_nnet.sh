#!/usr/bin/env bash
# Cross-entropy training of a DNN acoustic model on GMM-HMM alignments
# (Kaldi's steps/nnet/train.sh, frame level): log mel filterbank features
# at 100 or 60 frames per second, pdf targets from the alignments (moved to
# 60 fps with ali-resample), a held-out set of speakers split off the
# training data, and newbob learning-rate halving on the held-out loss.
# With --nj 1 nnet-train-frame runs every epoch itself; with --nj N > 1 each
# epoch trains N copies of the model on N parts of the training data as
# $cmd jobs (nnet-train-frame --one-epoch) and averages them with
# nnet-average, and nnet-train-frame --schedule-step judges the average on
# the held-out loss: the schedule is the C++ one either way, this script only
# launches the jobs.
# Writes <exp-dir>/final.nnet, pdf_counts (Kaldi text vector of pdf counts
# in the training alignments, for nnet-forward --prior), curve.tsv, curve.png,
# final.mdl and tree (copied from <ali-dir>), ali.gz (the alignments at the
# training frame rate), the features under <exp-dir>/data, logs under
# <exp-dir>/log/.  Prints a line per epoch of curve.tsv (learning rate,
# training and held-out loss and frame accuracy, status, speed; with --nj 1
# once nnet-train-frame is done, with --nj N after each epoch) and the best
# held-out accuracy (steps/lib/curve_lines.sh).
set -euo pipefail

# Begin configuration section.
nj=1               # parallel jobs: feature extraction, and data-parallel training if > 1
cmd=utils/run.pl
stage=0
# Features.
feat_type=lmfb     # lmfb: computed here from wav.scp; raw: <data-dir>/feats.scp as it is
frame_rate=100     # 100 (10 ms shift) or 60 (16.67 ms, exact; alignments resampled)
lmfb_opts="--num-mel-bins=40 --window-type=hamming --dither=0"
# Network: the paper's by default (conv 128 x 21x8, 5 x 1024 SELU, 512 bottleneck).
proto=             # a prototype file; empty: written from the options below
splice=10          # frames of context on each side
left_context=      # frames before the current one (empty: --splice)
right_context=     # frames after it (empty: --splice): live lip sync's look-ahead
conv_filters=128   # filters of the time-frequency convolution (0: none)
conv_patch_bins=8  # mel bins a filter spans
num_hidden=5       # fully connected SELU layers
hidden_dim=1024
bottleneck_dim=512 # linear bottleneck before the softmax (0: none)
init_seed=777
# Held-out data.
cv_spk_percent=10  # percent of the speakers held out (at least one)
cv_utt_percent=0   # if > 0: hold out this percent of the utterances instead
# Training.
# The gradient is summed over the minibatch, as in Kaldi's nnet1, but nnet1's
# 0.008 makes SELU networks diverge here (measured on egs/synth: NaN at 0.001
# with momentum 0.5; 0.0002 with momentum 0.5 the best of 5 settings tried).
learn_rate=0.0002
momentum=0.5
minibatch_size=256
randomizer_size=32768
randomizer_seed=777
max_iters=20
min_iters=0
keep_lr_iters=0
start_halving_impr=0.01
end_halving_impr=0.001
halving_factor=0.5
num_threads=1      # OpenBLAS threads per training job
train_opts=        # other nnet-train-frame options
# End configuration section.

echo "$0 $*"
. utils/parse_options.sh
. steps/lib/curve_lines.sh

if [ $# -ne 4 ]; then
  echo "Usage: steps/train_nnet.sh [options] <data-dir> <lang-dir> <ali-dir> <exp-dir>"
  echo " e.g.: steps/train_nnet.sh --nj 2 --frame-rate 60 --hidden-dim 256 --num-hidden 2 \\"
  echo "         data/train data/lang exp/mono_ali exp/dnn60"
  echo "<ali-dir> holds ali.*.gz (transition-ids at 100 fps) and final.mdl, as written by"
  echo "steps/align_si.sh; <data-dir> holds wav.scp (lmfb) or feats.scp (raw) and utt2spk."
  echo "main options (for others, see top of script file)"
  echo "  --nj <nj>                  # jobs; > 1: data-parallel training averaged each epoch"
  echo "  --cmd <cmd>                # how to run jobs (utils/run.pl, utils/slurm.pl)"
  echo "  --frame-rate <100|60>      # feature and target frame rate (default $frame_rate)"
  echo "  --feat-type <lmfb|raw>     # features computed here, or <data-dir>/feats.scp"
  echo "  --proto <file>             # network prototype (default: the options below)"
  echo "  --hidden-dim <n> --num-hidden <n> --bottleneck-dim <n> --conv-filters <n>"
  echo "  --left-context <n> --right-context <n>  # input window (default: --splice $splice each side)"
  echo "  --cv-spk-percent <p>       # held-out speakers (default $cv_spk_percent%)"
  echo "  --cv-utt-percent <p>       # held-out utterances instead of speakers"
  echo "  --learn-rate <r> --momentum <m> --max-iters <n> --min-iters <n>"
  echo "  --stage <stage>            # stage to start from"
  exit 1
fi

data=$1
lang=$2
alidir=$3
dir=$4

err() { echo "$0: $*" >&2; exit 1; }
for f in "$data/utt2spk" "$lang/phones.txt" "$alidir/final.mdl"; do
  [ -f "$f" ] || err "no such file $f"
done
ls "$alidir"/ali.*.gz > /dev/null 2>&1 || err "no alignments $alidir/ali.*.gz"
case "$frame_rate" in 100|60) ;; *) err "--frame-rate must be 100 or 60, got '$frame_rate'" ;; esac
case "$feat_type" in
  lmfb) [ -f "$data/wav.scp" ] || err "no such file $data/wav.scp (needed for --feat-type lmfb)" ;;
  raw) [ -f "$data/feats.scp" ] || err "no such file $data/feats.scp (needed for --feat-type raw)" ;;
  *) err "--feat-type must be lmfb or raw, got '$feat_type'" ;;
esac
[[ "$nj" =~ ^[1-9][0-9]*$ ]] || err "--nj must be a positive integer, got '$nj'"
[ -z "$proto" ] || [ -f "$proto" ] || err "no such prototype $proto"

mkdir -p "$dir/log"
echo "$frame_rate" > "$dir/frame_rate"
echo "$feat_type" > "$dir/feat_type"
cp "$alidir/final.mdl" "$dir/final.mdl"
[ -f "$alidir/tree" ] && cp "$alidir/tree" "$dir/tree"
cp "$lang/phones.txt" "$dir/phones.txt"
num_pdfs=$(gmm-info "$alidir/final.mdl" 2> /dev/null | awk '/^number of pdfs/ { print $4 }')
[ -n "$num_pdfs" ] || err "cannot read the number of pdfs of $alidir/final.mdl (gmm-info)"

# Stage 0: targets. The alignments are transition-ids at 100 fps; at 60 fps
# each output frame takes the input frame holding its centre time.
if [ "$stage" -le 0 ]; then
  echo "$0: stage 0: alignments of $alidir to pdf targets at $frame_rate fps (log: $dir/log/targets.log)"
  if [ "$frame_rate" = 100 ]; then
    resample="copy-int-vector"
  else
    resample="ali-resample --input-frame-rate=100 --output-frame-rate=$frame_rate"
  fi
  # shellcheck disable=SC2086
  $cmd "$dir/log/targets.log" \
    $resample "ark:gunzip -c $alidir/ali.*.gz |" "ark:| gzip -c > $dir/ali.gz" '&&' \
    ali-to-pdf "$alidir/final.mdl" "ark:gunzip -c $dir/ali.gz |" "ark,t:$dir/pdf.ark"
  # Kaldi's pdf_counts: a text vector of the frames per pdf, for --prior.
  awk -v n="$num_pdfs" '{ for (i = 2; i <= NF; i++) c[$i]++ }
    END { printf "["; for (p = 0; p < n; p++) printf " %d", c[p] + 0; print " ]" }' \
    "$dir/pdf.ark" > "$dir/pdf_counts"
  echo "$0: $(wc -l < "$dir/pdf.ark") utterances aligned, $num_pdfs pdfs, counts in $dir/pdf_counts"
fi

# Stage 1: features, only for the utterances that have alignments.
if [ "$stage" -le 1 ]; then
  awk '{ print $1 }' "$dir/pdf.ark" > "$dir/aligned_utts"
  rm -rf "$dir/data/all"
  utils/subset_data_dir.sh --utt-list "$dir/aligned_utts" "$data" "$dir/data/all"
  if [ "$feat_type" = lmfb ]; then
    opts="$lmfb_opts"
    [ "$frame_rate" = 60 ] && opts="$opts --frame-rate=60"
    echo "$opts" > "$dir/lmfb_opts"
    echo "$0: stage 1: compute-lmfb $opts on $data, $nj jobs (logs: $dir/log/lmfb.*.log)"
    sdata="$dir/data/all/split${nj}utt"
    rm -rf "$sdata"
    utils/split_data.sh "$dir/data/all" "$nj"
    mkdir -p "$dir/data/feats"
    feats_abs=$(cd "$dir/data/feats" && pwd)
    # shellcheck disable=SC2086
    $cmd JOB=1:"$nj" "$dir/log/lmfb.JOB.log" \
      compute-lmfb $opts "scp:$sdata/JOB/wav.scp" \
        "ark,scp:$feats_abs/lmfb.JOB.ark,$feats_abs/lmfb.JOB.scp"
    for n in $(seq "$nj"); do cat "$feats_abs/lmfb.$n.scp"; done | sort -k1,1 > "$dir/data/all/feats.scp"
  else
    echo "$0: stage 1: using the features of $data/feats.scp"
  fi
  # Held-out split: whole speakers spread evenly over the sorted list (or
  # utterances with --cv-utt-percent), so no held-out speaker is trained on.
  all="$dir/data/all"
  rm -rf "$dir/data/tr" "$dir/data/cv"
  if awk -v p="$cv_utt_percent" 'BEGIN { exit !(p > 0) }'; then
    n=$(wc -l < "$all/utt2spk")
    awk -v n="$n" -v p="$cv_utt_percent" 'BEGIN { m = int(n * p / 100 + 0.5); if (m < 1) m = 1
        for (i = 0; i < m; i++) want[int((i + 0.5) * n / m) + 1] = 1 }
      (NR in want) { print $1 }' "$all/utt2spk" > "$dir/cv_utts"
    utils/subset_data_dir.sh --utt-list "$dir/cv_utts" "$all" "$dir/data/cv"
    utils/filter_scp.pl --exclude "$dir/cv_utts" "$all/utt2spk" > "$dir/tr_utts"
    utils/subset_data_dir.sh --utt-list "$dir/tr_utts" "$all" "$dir/data/tr"
  else
    n=$(wc -l < "$all/spk2utt")
    [ "$n" -ge 2 ] || err "$all has $n speaker(s); a held-out speaker needs at least 2 (or use --cv-utt-percent)"
    awk -v n="$n" -v p="$cv_spk_percent" 'BEGIN { m = int(n * p / 100 + 0.5); if (m < 1) m = 1
        if (m >= n) m = n - 1; for (i = 0; i < m; i++) want[int((i + 0.5) * n / m) + 1] = 1 }
      (NR in want) { print $1 }' "$all/spk2utt" > "$dir/cv_spk"
    awk 'NR == FNR { cv[$1] = 1; next } !($1 in cv) { print $1 }' "$dir/cv_spk" "$all/spk2utt" > "$dir/tr_spk"
    utils/subset_data_dir.sh --spk-list "$dir/cv_spk" "$all" "$dir/data/cv"
    utils/subset_data_dir.sh --spk-list "$dir/tr_spk" "$all" "$dir/data/tr"
  fi
  echo "$0: training on $(wc -l < "$dir/data/tr/utt2spk") utterances, holding out $(wc -l < "$dir/data/cv/utt2spk") ($(wc -l < "$dir/data/cv/spk2utt") speakers)"
fi

# Stage 2: the initial network, with the global feature normalisation.
if [ "$stage" -le 2 ]; then
  feat_dim=$(feat-to-dim "scp:$dir/data/tr/feats.scp" - 2> /dev/null)
  [ -n "$feat_dim" ] || err "cannot read the features of $dir/data/tr/feats.scp"
  if [ -n "$proto" ]; then
    cp "$proto" "$dir/nnet.proto"
  else
    utils/make_am_proto.sh --feat-dim "$feat_dim" --splice "$splice" --left-context "${left_context:-$splice}" \
      --right-context "${right_context:-$splice}" --conv-filters "$conv_filters" \
      --conv-patch-bins "$conv_patch_bins" --num-hidden "$num_hidden" --hidden-dim "$hidden_dim" \
      --bottleneck-dim "$bottleneck_dim" "$num_pdfs" > "$dir/nnet.proto"
  fi
  echo "$0: stage 2: nnet-init $dir/nnet.proto (log: $dir/log/nnet-init.log)"
  $cmd "$dir/log/nnet-init.log" \
    nnet-init --seed="$init_seed" "--norm-feats=scp:$dir/data/tr/feats.scp" \
      "$dir/nnet.proto" "$dir/nnet.init"
  nnet-info "$dir/nnet.init" > "$dir/log/nnet-info.init.log" 2>&1
fi

tr_feats="scp:$dir/data/tr/feats.scp"
cv_feats="scp:$dir/data/cv/feats.scp"
targets="ark:$dir/pdf.ark"
common_opts="--momentum=$momentum --minibatch-size=$minibatch_size --randomizer-size=$randomizer_size --num-threads=$num_threads $train_opts"
curve="$dir/curve.tsv"
tdir="$dir/train"
# The schedule (newbob, resume, checkpoints, curve) is nnet-train-frame's.
sched_opts=(--learn-rate="$learn_rate" --randomizer-seed="$randomizer_seed" --max-iters="$max_iters"
  --min-iters="$min_iters" --keep-lr-iters="$keep_lr_iters" --start-halving-impr="$start_halving_impr"
  --end-halving-impr="$end_halving_impr" --halving-factor="$halving_factor"
  "--cv-feats=$cv_feats" "--cv-targets=$targets" --checkpoint-dir="$tdir")
# A field of the state nnet-train-frame writes after every epoch.
state() { awk -v k="$1" '$1 == k { print $2 }' "$tdir/state"; }

# Stage 3: training.
if [ "$stage" -le 3 ]; then
  # The epochs of this run (a rerun that resumes prints only the new ones).
  rows=$(curve_rows "$tdir/curve.tsv")
  if [ "$nj" -eq 1 ]; then
    echo "$0: stage 3: nnet-train-frame, newbob schedule, up to $max_iters epochs (log: $dir/log/train.log; checkpoints: $tdir; rerunning resumes)"
    # shellcheck disable=SC2086
    $cmd "$dir/log/train.log" \
      nnet-train-frame $common_opts "${sched_opts[@]}" "$dir/nnet.init" "$tr_feats" "$targets" "$dir/final.nnet"
    curve_epoch_lines "$0" "$tdir/curve.tsv" "$rows" loss
  else
    echo "$0: stage 3: data-parallel training, $nj jobs per epoch averaged with nnet-average, up to $max_iters epochs (logs: $dir/log/train.<epoch>.JOB.log, average.<epoch>.log, schedule.<epoch>.log; rerunning resumes)"
    sdata="$dir/data/tr/split${nj}utt"
    [ -d "$sdata" ] || utils/split_data.sh "$dir/data/tr" "$nj"
    # Each --schedule-step starts or resumes the schedule in $tdir, judges
    # the epoch given (if any), writes the model kept to final.nnet and in
    # the state what to train next; the jobs train it with --one-epoch.
    step() {  # <epoch> [options]
      local e=$1; shift
      # shellcheck disable=SC2086
      $cmd "$dir/log/schedule.$e.log" \
        nnet-train-frame --schedule-step=true $common_opts "${sched_opts[@]}" "$@" \
          "$dir/nnet.init" "$tr_feats" "$targets" "$dir/final.nnet"
    }
    step 0
    curve_epoch_lines "$0" "$tdir/curve.tsv" "$rows" loss
    rows=$(curve_rows "$tdir/curve.tsv")
    while [ "$(state finished)" = 0 ]; do
      it=$(($(state iter) + 1))
      rm -f "$tdir"/nnet.iter"$it".* "$tdir"/report."$it".*
      # shellcheck disable=SC2086
      $cmd JOB=1:"$nj" "$dir/log/train.$it.JOB.log" \
        nnet-train-frame --one-epoch=true $common_opts --learn-rate="$(state learn-rate)" \
          --randomizer-seed=$((randomizer_seed + 1000 * it)) --epoch-report="$tdir/report.$it.JOB" \
          "$tdir/$(state best-model)" "scp:$sdata/JOB/feats.scp" "$targets" "$tdir/nnet.iter$it.JOB"
      models=(); reports=()
      for n in $(seq "$nj"); do models+=("$tdir/nnet.iter$it.$n"); reports+=("$tdir/report.$it.$n"); done
      # The frames of each part weight its model.
      weights=$(awk '$1 == "frames" { print $2 }' "${reports[@]}" | paste -sd, -)
      $cmd "$dir/log/average.$it.log" nnet-average --weights="$weights" "${models[@]}" "$tdir/nnet.iter$it.avg"
      rm -f "${models[@]}"
      step "$it" --epoch-model="$tdir/nnet.iter$it.avg" --epoch-reports="$(IFS=,; echo "${reports[*]}")"
      rm -f "$tdir/nnet.iter$it.avg" "${reports[@]}"
      curve_epoch_lines "$0" "$tdir/curve.tsv" "$rows" loss
      rows=$(curve_rows "$tdir/curve.tsv")
    done
    echo "$0: best held-out loss $(state loss) ($tdir/$(state best-model))"
  fi
  cp "$tdir/curve.tsv" "$curve"
fi

# Stage 4: the training curve as a PNG.
if [ "$stage" -le 4 ]; then
  utils/plot_curve.sh --title "$(basename "$dir"): $frame_rate fps, cross-entropy training" \
    "$curve" "$dir/curve.png" 2> "$dir/log/plot.log" || echo "$0: no $dir/curve.png, see $dir/log/plot.log" >&2
fi
if [ -f "$curve" ]; then curve_summary "$0" "$curve" "$dir/curve.png" loss; fi
echo "$0: done: $dir/final.nnet, curve in $curve"
