#!/usr/bin/env bash
# local/run_dnn_fps.sh: the paper's Table 1 trend on the synthetic corpus:
# the same cross-entropy network trained on the same utterances with 40 log
# mel bins at 100 fps (10 ms shift) and at 60 fps (16.67 ms, alignments moved
# with ali-resample), scored by frame accuracy on voices never trained on.
#   cd egs/synth/s5 && . ./path.sh && local/run_dnn_fps.sh [--stage N]
# Stages: 0 corpus and lang, 1 MFCC + CMVN, 2 monophones, 3 alignments of
# train/dev/test, 4 the networks exp/dnn100 and exp/dnn60, 5 frame accuracy
# on dev and test (exp/dnn*/eval_<set>/accuracy), printed as a table.
# The targets are the monophone system's pdfs (127 here): this recipe has no
# triphones yet, so they stand in for the paper's 8419 senones.
set -euo pipefail
stage=0
nj=2              # jobs for corpus, features and GMM steps
train_nj=1        # > 1: data-parallel network training (nnet-average per epoch)
num_speakers=30
utts_per_speaker=15
totgauss=1000
# The paper's network at half width (conv 128 x 21x8, 5 SELU layers, linear
# bottleneck), so that each training takes minutes on 2 cores.
hidden_dim=512
num_hidden=5
bottleneck_dim=256
conv_filters=128
max_iters=20
cmd=utils/run.pl
. utils/parse_options.sh
if [ $# -ne 0 ]; then echo "Usage: local/run_dnn_fps.sh [--stage N] [--nj N] [--train-nj N]" >&2; exit 1; fi
# OpenBLAS's AVX-512 kernels for the network programs (see README), unless set.
export LIPKIT_FAST_BLAS="${LIPKIT_FAST_BLAS:-1}"

if [ "$stage" -le 0 ]; then
  local/make_corpus.sh --nj "$nj" --num-speakers "$num_speakers" \
    --utts-per-speaker "$utts_per_speaker" corpus data
  local/prepare_dict.sh data/{train,dev,test}/text data/local/dict
  utils/prepare_lang.sh data/local/dict '<unk>' data/local/lang_tmp data/lang
fi
if [ "$stage" -le 1 ]; then
  for s in train dev test; do
    compute-mfcc --dither=0 "scp:data/$s/wav.scp" "ark,scp:$PWD/data/$s/feats.ark,data/$s/feats.scp"
    compute-cmvn-stats "--spk2utt=ark:data/$s/spk2utt" "scp:data/$s/feats.scp" \
      "ark,scp:$PWD/data/$s/cmvn.ark,data/$s/cmvn.scp"
  done
fi
if [ "$stage" -le 2 ]; then
  steps/train_mono.sh --nj "$nj" --cmd "$cmd" --totgauss "$totgauss" data/train data/lang exp/mono
fi
if [ "$stage" -le 3 ]; then
  for s in train dev test; do
    steps/align_si.sh --nj "$nj" --cmd "$cmd" "data/$s" data/lang exp/mono "exp/mono_ali_$s"
  done
fi
if [ "$stage" -le 4 ]; then
  for rate in 100 60; do
    steps/train_nnet.sh --nj "$train_nj" --cmd "$cmd" --frame-rate "$rate" \
      --conv-filters "$conv_filters" --num-hidden "$num_hidden" --hidden-dim "$hidden_dim" \
      --bottleneck-dim "$bottleneck_dim" --max-iters "$max_iters" \
      data/train data/lang exp/mono_ali_train "exp/dnn$rate"
  done
fi
if [ "$stage" -le 5 ]; then
  # Held-out voices: features as the network was trained on them, targets
  # from the monophone alignments of these sets, resampled at 60 fps.
  for rate in 100 60; do
    d="exp/dnn$rate"
    for s in dev test; do
      e="$d/eval_$s"
      mkdir -p "$e"
      # shellcheck disable=SC2046
      compute-lmfb $(cat "$d/lmfb_opts") "scp:data/$s/wav.scp" "ark,scp:$PWD/$e/feats.ark,$e/feats.scp" 2> "$e/lmfb.log"
      if [ "$rate" = 100 ]; then resample="copy-int-vector"
      else resample="ali-resample --input-frame-rate=100 --output-frame-rate=$rate"; fi
      $resample "ark:gunzip -c exp/mono_ali_$s/ali.*.gz |" "ark:| gzip -c > $e/ali.gz" 2> "$e/ali.log"
      ali-to-pdf "exp/mono_ali_$s/final.mdl" "ark:gunzip -c $e/ali.gz |" "ark,t:$e/pdf.ark" 2>> "$e/ali.log"
      nnet-compute-accuracy --max-fail-frac=0.1 "$d/final.nnet" "scp:$e/feats.scp" "ark:$e/pdf.ark" \
        > "$e/accuracy" 2> "$e/accuracy.log"
    done
  done
  echo "frame accuracy of the CE networks (monophone pdf targets, voices not trained on):"
  printf '%-8s %-28s %-28s\n' "rate" "dev (frames, accuracy)" "test (frames, accuracy)"
  for rate in 100 60; do
    row=$(for s in dev test; do
      awk '{ for (i = 1; i < NF; i++) { if ($i == "frames") f = $(i + 1); if ($i == "accuracy") a = $(i + 1) } }
        END { printf "%-28s ", f " frames, " a "%" }' "exp/dnn$rate/eval_$s/accuracy"; done)
    printf '%-8s %s\n' "$rate fps" "$row"
  done
fi
