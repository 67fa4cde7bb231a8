#!/usr/bin/env bash
# egs/synth/s5/run.sh: lipkit from text to a face video, on synthetic data.
#
#   cd egs/synth/s5 && ./run.sh                 # the quick setting
#   ./run.sh --size tiny                         # minutes: what the tests run
#   ./run.sh --size large --nj 8 --cmd utils/slurm.pl
#   ./run.sh --stage 7 --stop-stage 8           # re-run some stages
#
# Stages (each says what it starts and where its logs are):
#   0  AM corpus: TTS voices reading sentences, the engines' phone timings
#      as truth (local/make_corpus.sh); dictionary and lang directory
#   1  MFCC + CMVN for the GMM
#   2  monophone GMM-HMM, flat start (steps/train_mono.sh); alignments
#      (steps/align_si.sh)
#   3  DNN acoustic model on 40 log mel filterbanks at 60 fps, cross-entropy
#      on the senone alignments moved to 60 fps (steps/train_nnet.sh);
#      held-out speakers' frame accuracy
#   4  sMBR sequence training of the DNN (steps/train_nnet_smbr.sh; run
#      with --smbr true)
#   5  AV corpus audio: new voices (subjects) and new sentences; 60 fps
#      filterbanks
#   6  AV corpus faces: per subject a face, personalisation from RGB-D,
#      ground truth from the phone timings rendered to RGB-D and fitted
#      (local/make_av_corpus.sh): fitted labels for training
#   7  regressors: the AM cut at its bottleneck plus a linear head trained
#      with MAE (nnet-regress), and the same network from a random start
#   8  evaluation on the test subjects (local/evaluate.sh): exp/eval/results.md
#   9  animation of real human speech no model saw (local/animate.sh):
#      LibriVox clips (pocketsphinx-testdata) and Asterisk prompts
set -euo pipefail
stage=0
stop_stage=100
size=quick
nj=2
cmd=""
smbr=false
seed=1
usage="Usage: ./run.sh [options]   (from egs/synth/s5, after make at the top)
Options:
  --size tiny|quick|large   corpus and model size (default $size):
                            tiny   a few minutes; checks that every stage works
                            quick  about 25 minutes on 2 cores
                            large  about 5 h of AM speech, the paper's network;
                                   about 10 hours on 2 cores, less with --nj
  --stage N --stop-stage M  run stages N..M (default $stage..$stop_stage)
  --nj N                    parallel jobs (default $nj)
  --cmd CMD                 job runner (default utils/run.pl; utils/slurm.pl)
  --smbr BOOL               run stage 4, sMBR training (default $smbr)
  --seed N                  seed of the corpora (default $seed)
e.g.: ./run.sh --size tiny"
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here"
. ./path.sh
. utils/parse_options.sh
if [ $# -ne 0 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
[ -n "$cmd" ] || cmd=utils/run.pl
root="$LIPKIT_ROOT"
err() { echo "run.sh: $*" >&2; exit 1; }

case "$size" in
  tiny)
    am_spk=6; am_utts=4; totgauss=200; mono_iters=10
    nn_opts="--hidden-dim 64 --num-hidden 2 --bottleneck-dim 32 --conv-filters 0 --learn-rate 0.002 --momentum 0 --max-iters 2"
    av_spk=4; av_utts=3; av_res="--width 160 --height 120 --pers-frames 8"
    reg_opts="--max-iters=3 --min-iters=2"; render="--width 96 --height 96"
    real_clips=1 ;;
  quick)
    am_spk=24; am_utts=20; totgauss=1000; mono_iters=40
    nn_opts="--hidden-dim 512 --num-hidden 5 --bottleneck-dim 512 --conv-filters 64 --learn-rate 0.0005 --momentum 0 --max-iters 10"
    av_spk=12; av_utts=25; av_res="--width 320 --height 240"
    reg_opts="--learn-rate=0.005 --min-iters=5 --max-iters=20"; render="--width 240 --height 240"
    real_clips=3 ;;
  large)
    am_spk=100; am_utts=60; totgauss=2000; mono_iters=40
    nn_opts="--max-iters 15"
    av_spk=40; av_utts=40; av_res="--width 640 --height 480"
    reg_opts="--learn-rate=0.005 --min-iters=5 --max-iters=20"; render="--width 320 --height 320"
    real_clips=8 ;;
  *) err "--size must be tiny, quick or large, got '$size'" ;;
esac

start_time=$(date +%s)
step() {  # step <n> <what> <log-place>: announces a stage
  echo "run.sh: stage $1 ($(( $(date +%s) - start_time )) s): $2; logs in $3" >&2
}
run_stage() { [ "$stage" -le "$1" ] && [ "$stop_stage" -ge "$1" ]; }

generic="$root/models/generic/generic.mdl"
n51="$root/conf/bsc_names_51.txt"
s32="$root/conf/bsc_names_speech32.txt"

if run_stage 0; then
  step 0 "AM corpus of $am_spk voices x $am_utts sentences" corpus/log
  local/make_corpus.sh --seed "$seed" --nj "$nj" --cmd "$cmd" --num-speakers "$am_spk" \
    --utts-per-speaker "$am_utts" corpus data
  local/prepare_dict.sh data/{train,dev,test}/text data/local/dict
  utils/prepare_lang.sh data/local/dict '<unk>' data/local/lang_tmp data/lang
fi

if run_stage 1; then
  step 1 "MFCC + CMVN of the training set (GMM features)" exp/make_feats
  mkdir -p exp/make_feats feats
  compute-mfcc --dither=0 scp:data/train/wav.scp "ark,scp:$PWD/feats/mfcc_train.ark,data/train/feats.scp" \
    2> exp/make_feats/mfcc_train.log
  compute-cmvn-stats --spk2utt=ark:data/train/spk2utt scp:data/train/feats.scp \
    "ark,scp:$PWD/feats/cmvn_train.ark,data/train/cmvn.scp" 2>> exp/make_feats/mfcc_train.log
fi

if run_stage 2; then
  step 2 "monophone GMM-HMM ($totgauss Gaussians) and alignments" exp/mono/log
  steps/train_mono.sh --nj "$nj" --cmd "$cmd" --totgauss "$totgauss" --num-iters "$mono_iters" \
    data/train data/lang exp/mono
  steps/align_si.sh --nj "$nj" --cmd "$cmd" data/train data/lang exp/mono exp/mono_ali
fi

if run_stage 3; then
  step 3 "DNN acoustic model, cross-entropy at 60 fps" exp/dnn/log
  # shellcheck disable=SC2086
  steps/train_nnet.sh --nj 1 --cmd "$cmd" --num-threads "$nj" --frame-rate 60 $nn_opts \
    data/train data/lang exp/mono_ali exp/dnn
fi
am=exp/dnn

if run_stage 4 && $smbr; then
  step 4 "sMBR sequence training" exp/dnn_smbr/log
  steps/train_nnet_smbr.sh --nj "$nj" --cmd "$cmd" exp/dnn exp/mono_ali exp/dnn_smbr
fi
if $smbr && [ -s exp/dnn_smbr/final.nnet ]; then am=exp/dnn_smbr; fi

if run_stage 5; then
  step 5 "AV corpus audio: $av_spk new voices x $av_utts new sentences" corpus_av/log
  local/make_corpus.sh --seed "$seed" --nj "$nj" --cmd "$cmd" --num-speakers "$av_spk" \
    --utts-per-speaker "$av_utts" --first-speaker "$am_spk" --first-sentence $(( am_spk * am_utts )) \
    corpus_av data/av
  mkdir -p exp/make_feats feats
  for s in train dev test; do
    [ -d "data/av/$s" ] || err "the AV corpus has no $s subjects (use more --size)"
    compute-lmfb --config=conf/lmfb60.conf "scp:data/av/$s/wav.scp" \
      "ark,scp:$PWD/feats/av_fb60_$s.ark,data/av/$s/feats.scp" 2> "exp/make_feats/av_fb60_$s.log"
  done
fi

if run_stage 6; then
  [ -f "$generic" ] || bash "$root/models/make-generic-model.sh"
  for s in train dev test; do
    step 6 "AV corpus faces of the $s subjects: personalise, render RGB-D, fit" "exp/av/$s/log"
    # shellcheck disable=SC2086
    local/make_av_corpus.sh --seed "$seed" --nj "$nj" --cmd "$cmd" $av_res "$generic" "data/av/$s" "exp/av/$s"
  done
fi

if run_stage 7; then
  for init in am rand; do
    d=exp/regress_$init
    step 7 "regressor from $([ $init = am ] && echo "the AM $am" || echo "a random start")" "$d/log"
    steps/train_regressor.sh --random-init "$([ $init = rand ] && echo true || echo false)" \
      --regress-opts "$reg_opts" --num-threads "$nj" --fbank-config conf/lmfb60.conf \
      "$am" data/av/train exp/av/train data/av/dev exp/av/dev "$d"
  done
fi

if run_stage 8; then
  step 8 "evaluation on the test subjects" exp/eval
  local/evaluate.sh --face "$generic" --train-labels scp:exp/av/train/bsc_fit.scp \
    data/av/test exp/av/test exp/eval exp/regress_am exp/regress_rand
  # Curves and a side-by-side video of one test utterance: prediction | truth.
  utt="$(head -n 1 data/av/test/feats.scp | awk '{ print $1 }')"
  bsc-map-names --from-names="$s32" --to-names="$n51" ark:exp/eval/regress_am/pp.ark \
    ark:exp/eval/regress_am/pp51.ark 2> exp/eval/log/map.log
  utils/plot_bsc.sh --names "$s32" --compare scp:exp/av/test/bsc_true.scp --compare-names "$n51" \
    --labels predicted,truth --title "$utt: AM-initialised prediction (post-processed) and truth" \
    ark:exp/eval/regress_am/pp.ark "$utt" exp/eval/curves_"$utt".png 2> exp/eval/log/plot.log
  wav="$(awk -v u="$utt" '$1 == u { print $2 }' data/av/test/wav.scp)"
  # shellcheck disable=SC2086
  utils/make_video.sh $render --compare scp:exp/av/test/bsc_true.scp "$generic" \
    ark:exp/eval/regress_am/pp51.ark "$utt" "$wav" exp/eval/"$utt".mp4 2> exp/eval/log/video.log ||
    err "video failed (see exp/eval/log/video.log)"
fi

if run_stage 9; then
  step 9 "animating real speech no model saw" exp/animate
  clips=()
  for f in /usr/share/pocketsphinx/test/data/librivox/*.wav; do [ -f "$f" ] && clips+=("$f"); done
  clips=("${clips[@]:0:$real_clips}")
  for f in hello-world demo-thanks; do
    [ -f "/usr/share/asterisk/sounds/en_US_f_Allison/$f.wav" ] && clips+=("/usr/share/asterisk/sounds/en_US_f_Allison/$f.wav")
  done
  [ "${#clips[@]}" -gt 0 ] || err "no real speech found (install pocketsphinx-testdata, asterisk-core-sounds-en-wav: make deps)"
  for f in "${clips[@]}"; do
    u="$(basename "$f" .wav)"
    # shellcheck disable=SC2086
    local/animate.sh $render --face "$generic" exp/regress_am "$f" "exp/animate/$u"
  done
fi

echo "run.sh: done in $(( $(date +%s) - start_time )) s." >&2
if [ -f exp/eval/results.md ]; then
  echo "run.sh: results: $here/exp/eval/results.md; curves and video: $here/exp/eval/; animations of real speech: $here/exp/animate/*/" >&2
fi
