#!/usr/bin/env bash
# egs/librispeech/s5/run.sh: the same steps as egs/synth/s5 on real data:
# the acoustic model on LibriSpeech (openslr.org/12, read English, 16 kHz
# FLAC), the regressors on your own audio-visual captures.
#
#   ./run.sh --corpus /data/LibriSpeech --av-dir /data/my_av_corpus
#
# Stages:
#   0  data directories from LibriSpeech's layout (local/data_prep.sh), the
#      dictionary (CMUdict, espeak-ng for the rest) and the lang directory
#   1  MFCC + CMVN
#   2  monophone GMM-HMM and alignments
#   3  DNN acoustic model, cross-entropy, 40 log mel filterbanks at 60 fps
#   4  sMBR (--smbr true)
#   5  the AV corpus: <av-dir>/{train,dev,test}/ each with wav.scp and
#      either livelink.list ('<utt> <Live Link Face CSV>', recorded with the
#      iPhone app beside the audio; bsc-import resamples them to 60 fps) or
#      bsc.scp (BSC matrices you fitted yourself, e.g. with bsc-fit-rgbd on
#      RGB-D captures: see egs/synth/s5/local/make_av_corpus.sh for the
#      personalisation and fitting commands); 60 fps filterbanks
#   6  regressors: AM-initialised and random-initialised (nnet-regress)
#   7  evaluation on the test captures (MAE, lip metrics on the face model)
#      and animation of the test audio
set -euo pipefail
stage=0
stop_stage=100
nj=4
cmd=""
corpus=""
train_set=train-clean-100
dev_set=dev-clean
av_dir=""
smbr=false
timecode_rate=60
nn_opts="--max-iters 15"
usage="Usage: ./run.sh [options] --corpus <LibriSpeech-dir> --av-dir <av-corpus-dir>
Options:
  --corpus DIR           LibriSpeech root (holds SPEAKERS.TXT and the subsets)
  --train-set NAME       training subset (default $train_set; train-clean-360 and
                         train-other-500 can be combined with utils/combine_data.sh)
  --dev-set NAME         (default $dev_set)
  --av-dir DIR           your audio-visual corpus (see stage 5 above)
  --timecode-rate FPS    rate the Live Link Face takes were recorded at (default $timecode_rate)
  --stage N --stop-stage M --nj N --cmd CMD --smbr BOOL
  --nn-opts 'OPTS'       steps/train_nnet.sh options (default: the paper's network)
e.g.: ./run.sh --corpus /data/LibriSpeech --av-dir /data/av --nj 8 --cmd utils/slurm.pl"
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here"
. ./path.sh
. utils/parse_options.sh
if [ $# -ne 0 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
[ -n "$cmd" ] || cmd=utils/run.pl
root="$LIPKIT_ROOT"
err() { echo "run.sh: $*" >&2; exit 1; }
run_stage() { [ "$stage" -le "$1" ] && [ "$stop_stage" -ge "$1" ]; }
step() { echo "run.sh: stage $1: $2; logs in $3" >&2; }
n51="$root/conf/bsc_names_51.txt"
s32="$root/conf/bsc_names_speech32.txt"
generic="$root/models/generic/generic.mdl"
synth_local="$root/egs/synth/s5/local"

if run_stage 0; then
  [ -d "$corpus/$train_set" ] || err "--corpus: no $corpus/$train_set (LibriSpeech's layout)"
  step 0 "data directories from $corpus" data
  local/data_prep.sh "$corpus/$train_set" data/train
  local/data_prep.sh "$corpus/$dev_set" data/dev
  local/prepare_dict.sh data/train/text data/dev/text data/local/dict
  utils/prepare_lang.sh data/local/dict '<unk>' data/local/lang_tmp data/lang
fi
if run_stage 1; then
  step 1 "MFCC + CMVN" exp/make_feats
  mkdir -p exp/make_feats feats
  utils/split_data.sh data/train "$nj"
  $cmd JOB=1:"$nj" exp/make_feats/mfcc.JOB.log \
    compute-mfcc --dither=0 scp:data/train/split"$nj"/JOB/wav.scp \
      "ark,scp:$PWD/feats/mfcc.JOB.ark,$PWD/feats/mfcc.JOB.scp"
  cat feats/mfcc.*.scp | sort > data/train/feats.scp
  compute-cmvn-stats --spk2utt=ark:data/train/spk2utt scp:data/train/feats.scp \
    "ark,scp:$PWD/feats/cmvn_train.ark,data/train/cmvn.scp" 2> exp/make_feats/cmvn.log
fi
if run_stage 2; then
  step 2 "monophone GMM-HMM and alignments" exp/mono/log
  steps/train_mono.sh --nj "$nj" --cmd "$cmd" --totgauss 2000 data/train data/lang exp/mono
  steps/align_si.sh --nj "$nj" --cmd "$cmd" data/train data/lang exp/mono exp/mono_ali
fi
if run_stage 3; then
  step 3 "DNN acoustic model at 60 fps" exp/dnn/log
  # shellcheck disable=SC2086
  steps/train_nnet.sh --nj "$nj" --cmd "$cmd" --frame-rate 60 $nn_opts data/train data/lang exp/mono_ali exp/dnn
fi
am=exp/dnn
if run_stage 4 && $smbr; then
  step 4 "sMBR" exp/dnn_smbr/log
  steps/train_nnet_smbr.sh --nj "$nj" --cmd "$cmd" exp/dnn exp/mono_ali exp/dnn_smbr
fi
if $smbr && [ -s exp/dnn_smbr/final.nnet ]; then am=exp/dnn_smbr; fi

if run_stage 5; then
  [ -d "$av_dir" ] || err "--av-dir: no directory '$av_dir'"
  step 5 "AV corpus from $av_dir" exp/av
  mkdir -p exp/av feats
  for s in train dev test; do
    a="$av_dir/$s"; d="data/av/$s"; l="exp/av/$s"
    [ -s "$a/wav.scp" ] || err "$a/wav.scp is missing"
    mkdir -p "$d" "$l"
    cp "$a/wav.scp" "$d/"
    if [ -s "$a/livelink.list" ]; then
      bsc-import --timecode-rate="$timecode_rate" --names="$n51" "$a/livelink.list" \
        "ark,scp:$PWD/$l/bsc_fit.ark,$l/bsc_fit.scp" 2> "$l/import.log" ||
        err "bsc-import failed (see $l/import.log)"
    elif [ -s "$a/bsc.scp" ]; then
      cp "$a/bsc.scp" "$l/bsc_fit.scp"
    else
      err "$a has neither livelink.list nor bsc.scp"
    fi
    # Real captures have no separate ground truth: the labels are the reference.
    cp "$l/bsc_fit.scp" "$l/bsc_true.scp"
    compute-lmfb --config="$root/egs/synth/s5/conf/lmfb60.conf" scp:"$d/wav.scp" \
      "ark,scp:$PWD/feats/av_$s.ark,$d/feats.scp" 2> "$l/lmfb.log"
    [ -s "$a/phones.ctm" ] && cp "$a/phones.ctm" "$d/"
  done
fi
if run_stage 6; then
  for init in am rand; do
    d=exp/regress_$init
    step 6 "regressor ($init)" "$d/log"
    steps/train_regressor.sh --random-init "$([ $init = rand ] && echo true || echo false)" \
      "$am" data/av/train exp/av/train data/av/dev exp/av/dev "$d"
  done
fi
if run_stage 7; then
  step 7 "evaluation and animation of the test audio" exp/eval
  [ -f "$generic" ] || bash "$root/models/make-generic-model.sh"
  # Lip closure needs phone timings (data/av/test/phones.ctm, e.g. from
  # steps/align_si.sh and ali-to-phones --ctm-output); without them an empty
  # CTM scores the other metrics.
  [ -s data/av/test/phones.ctm ] || awk '{ print $1, 1, 0, 0.01, "SIL" }' data/av/test/wav.scp > data/av/test/phones.ctm
  "$synth_local/evaluate.sh" --face "$generic" --train-labels scp:exp/av/train/bsc_fit.scp \
    data/av/test exp/av/test exp/eval exp/regress_am exp/regress_rand
  head -n 3 data/av/test/wav.scp | while read -r utt wav; do
    "$synth_local/animate.sh" --utt "$utt" --face "$generic" exp/regress_am "$wav" "exp/animate/$utt"
  done
fi
