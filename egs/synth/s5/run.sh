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
#      as truth (local/make_corpus.sh); dictionary and lang directory; with
#      --augment true a degraded copy of every training utterance (noise,
#      reverberation, telephone band, level: utils/augment_data_dir.sh)
#   1  MFCC + CMVN for the GMM
#   2  GMM-HMM stages of the paper's section 3.1: monophones from a flat
#      start (steps/train_mono.sh), delta triphones (steps/train_deltas.sh),
#      LDA+MLLT (steps/train_lda_mllt.sh), SAT with fMLLR
#      (steps/train_sat.sh), alignments of each from the one before and the
#      final tied-triphone (senone) alignments (steps/align_fmllr.sh);
#      --am-targets mono stops after the monophones
#   3  DNN acoustic model on 40 log mel filterbanks at 60 fps, cross-entropy
#      on the senone alignments moved to 60 fps (steps/train_nnet.sh);
#      held-out speakers' frame accuracy
#   4  sMBR sequence training of the DNN (steps/train_nnet_smbr.sh; run
#      with --smbr true; its denominator graph needs context-independent
#      pdfs, so it runs with --am-targets mono)
#   5  AV corpus audio: new voices (subjects) and new sentences; 60 fps
#      filterbanks (of degraded copies of the training subjects' too)
#   6  AV corpus faces: per subject a face, personalisation from RGB-D,
#      ground truth from the phone timings rendered to RGB-D and fitted
#      (local/make_av_corpus.sh): fitted labels for training
#   7  regressors: the AM cut at its bottleneck plus a linear head trained
#      with MAE (nnet-regress; the paper's, the reference row), the same
#      network from a random start, the AM with its top two layers
#      fine-tuned with the head, the head seeing the bottleneck of 7 frames
#      spread over +-0.2 s around each one, and that one trained with more
#      weight on the frames of p, b and m; each with the AM beside it (vad/)
#      for the gates of post-processing
#   8  post-processing scales chosen on the dev subjects
#      (local/tune_postprocess.sh), evaluation on the test subjects
#      (local/evaluate.sh): exp/eval/results.md
#   9  animation of real human speech no model saw (local/animate.sh: the
#      paper's regressor, post-processed, at rest where the AM hears silence
#      and with the lips closed where it hears p, b, m): LibriVox clips
#      (pocketsphinx-testdata)
#      and Asterisk prompts; their closed lips in pauses and open lips in
#      speech (local/score_real.sh)
set -euo pipefail
stage=0
stop_stage=100
size=quick
nj=2
cmd=""
smbr=false
am_targets=sat
augment=true
pad_silence=true
closure_weight=6
context=-12,-8,-4,0,4,8,12
am_context=
regressors="am rand am_ft am_ctx am_ctx_w"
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
  --am-targets sat|mono     the DNN's targets: tied-triphone senones of the SAT
                            stage (the paper's) or monophone pdfs (default $am_targets)
  --augment BOOL            train the networks on clean and degraded speech (one
                            noisy, reverberant, telephone-band or quieter copy of
                            every training utterance; default $augment)
  --pad-silence BOOL        0.2 to 0.8 s of silence before and after every
                            utterance of the AV corpus, as recordings have (default
                            $pad_silence); the AM corpus stays as the engines speak
                            it (flat-start GMMs lose paths in long padded silence)
  --closure-weight W        the am_ctx_w regressor's weight on the frames of p, b, m
                            (local/closure_weights.sh --phones; default $closure_weight,
                            chosen on the dev subjects)
  --am-context L,R          the AM's input window: L frames before and R after
                            the current one (default 10,10: the paper's 21 frames).
                            R sets live lip sync's look-ahead (online-animate): 15,5
                            is also 21 frames, with 5 / 60 s = 83 ms of it
  --context OFFSETS         frames of the bottleneck the am_ctx heads see
                            (nnet-regress --context; default $context)
  --regressors LIST         stage 7 trains these of 'am rand am_ft am_ctx am_ctx_w'
                            (default all; 'am_w': the paper's head weighted where the
                            labels close the lips); stage 8 scores those trained
  --smbr BOOL               run stage 4, sMBR training (default $smbr; needs
                            --am-targets mono)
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
[ -z "$am_context" ] || [[ "$am_context" =~ ^[0-9]+,[0-9]+$ ]] ||
  err "--am-context must be L,R (frames before and after, e.g. 18,2), got '$am_context'"
case "$am_targets" in sat|mono) ;; *) err "--am-targets must be sat or mono, got '$am_targets'" ;; esac
if $smbr && [ "$am_targets" != mono ]; then
  err "--smbr true needs --am-targets mono: the sMBR denominator graph is built over context-independent pdfs and cannot expand triphone context yet"
fi

case "$size" in
  tiny)
    am_spk=6; am_utts=4; totgauss=200; mono_iters=10
    tri_leaves="100 150 200"; tri_gauss="400 600 800"; tri_iters=10
    nn_opts="--hidden-dim 64 --num-hidden 2 --bottleneck-dim 32 --conv-filters 0 --learn-rate 0.002 --momentum 0 --max-iters 2"
    av_spk=4; av_utts=3; av_res="--width 160 --height 120 --pers-frames 8"
    reg_opts="--max-iters=3 --min-iters=2"; render="--width 96 --height 96"
    real_clips=1 ;;
  quick)
    am_spk=24; am_utts=20; totgauss=1000; mono_iters=40
    tri_leaves="400 600 800"; tri_gauss="3000 5000 7000"; tri_iters=25
    nn_opts="--hidden-dim 512 --num-hidden 5 --bottleneck-dim 512 --conv-filters 64 --learn-rate 0.0005 --momentum 0 --max-iters 8"
    av_spk=12; av_utts=25; av_res="--width 320 --height 240"
    reg_opts="--learn-rate=0.005 --min-iters=5 --max-iters=20"; render="--width 240 --height 240"
    real_clips=3 ;;
  large)
    am_spk=100; am_utts=60; totgauss=2000; mono_iters=40
    tri_leaves="1500 2500 3500"; tri_gauss="15000 25000 40000"; tri_iters=35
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
  if $augment; then
    rm -rf data/train_aug
    utils/augment_data_dir.sh --seed "$seed" --keep-original true data/train data/train_aug
  fi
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
  if [ "$am_targets" = sat ]; then
    read -r l1 l2 l3 <<< "$tri_leaves"; read -r g1 g2 g3 <<< "$tri_gauss"
    tri_opts=(--nj "$nj" --cmd "$cmd" --num-iters "$tri_iters" --max-iter-inc $((tri_iters * 25 / 35))
              --realign-iters "$((tri_iters * 10 / 35)) $((tri_iters * 20 / 35)) $((tri_iters * 30 / 35))")
    step 2 "delta triphones ($l1 leaves, $g1 Gaussians)" exp/tri1/log
    steps/train_deltas.sh "${tri_opts[@]}" "$l1" "$g1" data/train data/lang exp/mono_ali exp/tri1
    steps/align_si.sh --nj "$nj" --cmd "$cmd" data/train data/lang exp/tri1 exp/tri1_ali
    step 2 "LDA+MLLT triphones ($l2 leaves, $g2 Gaussians)" exp/tri2/log
    steps/train_lda_mllt.sh "${tri_opts[@]}" "$l2" "$g2" data/train data/lang exp/tri1_ali exp/tri2
    steps/align_si.sh --nj "$nj" --cmd "$cmd" data/train data/lang exp/tri2 exp/tri2_ali
    step 2 "speaker-adaptive training, fMLLR ($l3 leaves, $g3 Gaussians) and senone alignments" exp/tri3/log
    steps/train_sat.sh "${tri_opts[@]}" "$l3" "$g3" data/train data/lang exp/tri2_ali exp/tri3
    steps/align_fmllr.sh --nj "$nj" --cmd "$cmd" data/train data/lang exp/tri3 exp/tri3_ali
  fi
fi
ali=exp/mono_ali
[ "$am_targets" = mono ] || ali=exp/tri3_ali
nn_data=data/train
if $augment; then
  # The degraded copies have their sources' lengths: their alignments are
  # the sources' (the GMMs were trained on clean speech only).
  nn_data=data/train_aug
  if run_stage 3; then
    [ -s data/train_aug/utt2orig ] || err "no data/train_aug (run stage 0 with --augment true)"
    rm -rf "${ali}_aug"; mkdir -p "${ali}_aug"
    for f in final.mdl tree; do [ -f "$ali/$f" ] && cp "$ali/$f" "${ali}_aug/"; done
    copy-int-vector "ark:gunzip -c $ali/ali.*.gz |" ark,t:- 2> "${ali}_aug/copy.log" |
      utils/map_table_keys.sh --keep-original true data/train_aug/utt2orig 2>> "${ali}_aug/copy.log" |
      copy-int-vector ark,t:- "ark:| gzip -c > ${ali}_aug/ali.1.gz" 2>> "${ali}_aug/copy.log" ||
      err "could not map the alignments to the degraded copies (see ${ali}_aug/copy.log)"
  fi
  ali="${ali}_aug"
fi

if [ -n "$am_context" ]; then
  nn_opts="$nn_opts --left-context ${am_context%,*} --right-context ${am_context#*,}"
fi
if run_stage 3; then
  step 3 "DNN acoustic model, cross-entropy at 60 fps on the alignments of $ali ($nn_data)" exp/dnn/log
  # shellcheck disable=SC2086
  steps/train_nnet.sh --nj 1 --cmd "$cmd" --num-threads "$nj" --frame-rate 60 $nn_opts \
    "$nn_data" data/lang "$ali" exp/dnn
fi
am=exp/dnn

if run_stage 4 && $smbr; then
  step 4 "sMBR sequence training" exp/dnn_smbr/log
  steps/train_nnet_smbr.sh --nj "$nj" --cmd "$cmd" exp/dnn "$ali" exp/dnn_smbr
fi
if $smbr && [ -s exp/dnn_smbr/final.nnet ]; then am=exp/dnn_smbr; fi

if run_stage 5; then
  step 5 "AV corpus audio: $av_spk new voices x $av_utts new sentences" corpus_av/log
  local/make_corpus.sh --seed "$seed" --nj "$nj" --cmd "$cmd" --num-speakers "$av_spk" \
    --utts-per-speaker "$av_utts" --first-speaker "$am_spk" --first-sentence $(( am_spk * am_utts )) \
    corpus_av data/av
  if $pad_silence; then local/pad_silence.sh --seed $(( seed + 100 )) data/av/train data/av/dev data/av/test; fi
  mkdir -p exp/make_feats feats
  for s in train dev test; do
    [ -d "data/av/$s" ] || err "the AV corpus has no $s subjects (use more --size)"
    compute-lmfb --config=conf/lmfb60.conf "scp:data/av/$s/wav.scp" \
      "ark,scp:$PWD/feats/av_fb60_$s.ark,data/av/$s/feats.scp" 2> "exp/make_feats/av_fb60_$s.log"
  done
  if $augment; then
    rm -rf data/av/train_degraded
    utils/augment_data_dir.sh --seed "$seed" data/av/train data/av/train_degraded
    compute-lmfb --config=conf/lmfb60.conf "scp:data/av/train_degraded/wav.scp" \
      "ark,scp:$PWD/feats/av_fb60_train_degraded.ark,data/av/train_degraded/feats.scp" \
      2> "exp/make_feats/av_fb60_train_degraded.log"
  fi
fi

if run_stage 6; then
  [ -f "$generic" ] || bash "$root/models/make-generic-model.sh"
  for s in train dev test; do
    step 6 "AV corpus faces of the $s subjects: personalise, render RGB-D, fit" "exp/av/$s/log"
    # shellcheck disable=SC2086
    local/make_av_corpus.sh --seed "$seed" --nj "$nj" --cmd "$cmd" $av_res "$generic" "data/av/$s" "exp/av/$s"
  done
fi

reg_train=data/av/train
reg_labels=exp/av/train
if $augment; then
  # The regressors learn from clean and degraded audio with the same labels.
  reg_train=data/av/train_aug
  reg_labels=exp/av/train_aug
  if run_stage 7; then
    [ -s data/av/train_degraded/utt2orig ] || err "no data/av/train_degraded (run stage 5 with --augment true)"
    mkdir -p "$reg_train" "$reg_labels"
    sort -m data/av/train/feats.scp data/av/train_degraded/feats.scp > "$reg_train/feats.scp"
    utils/map_table_keys.sh --keep-original true data/av/train_degraded/utt2orig \
      < exp/av/train/bsc_fit.scp > "$reg_labels/bsc_fit.scp"
  fi
fi
if run_stage 7; then
  # The paper's system (the AM frozen up to its bottleneck, a linear head:
  # the reference row), the same network from a random start, and beyond the
  # paper the AM's top two layers (bottleneck and last hidden) fine-tuned
  # with the head; the head seeing the bottleneck of --context frames (a
  # closure is silence or a murmur: what tells a p from a pause is the
  # release and the transitions around it); and that head with the frames
  # of p, b and m weighted --closure-weight (under MAE a closure of a few
  # frames among open ones is what the median gives up first).  Each
  # regressor directory gets the AM and its transition model under vad/,
  # so that local/animate.sh can rest the face where the AM hears silence.
  for init in $regressors; do
    d=exp/regress_$init
    ropts="$reg_opts"
    case $init in
      am) what="the AM $am"; opts=(--random-init false) ;;
      rand) what="a random start"; opts=(--random-init true) ;;
      am_ft) what="the AM $am, its top two layers fine-tuned"; opts=(--random-init false)
             ropts="$reg_opts --unfreeze-top=2" ;;
      am_w) what="the AM $am, closures weighted $closure_weight"; opts=(--random-init false)
            mkdir -p "$d"
            local/closure_weights.sh --weight "$closure_weight" --face "$generic" \
              scp:exp/av/train/bsc_fit.scp ark,t:- 2> "$d/closure_weights.log" |
              if $augment; then utils/map_table_keys.sh --keep-original true data/av/train_degraded/utt2orig; else cat; fi \
              > "$d/frame_weights.txt" || err "closure weights failed (see $d/closure_weights.log)"
            ropts="$reg_opts --frame-weights=ark,t:$d/frame_weights.txt" ;;
      am_ctx) what="the AM $am, the head seeing frames $context"; opts=(--random-init false)
              ropts="$reg_opts --context=$context" ;;
      am_ctx_w) what="the AM $am, the head seeing frames $context, p b m weighted $closure_weight"
                opts=(--random-init false)
                mkdir -p "$d"
                local/closure_weights.sh --weight "$closure_weight" --phones data/av/train/phones.ctm \
                  scp:exp/av/train/bsc_fit.scp ark,t:- 2> "$d/closure_weights.log" |
                  if $augment; then utils/map_table_keys.sh --keep-original true data/av/train_degraded/utt2orig; else cat; fi \
                  > "$d/frame_weights.txt" || err "closure weights failed (see $d/closure_weights.log)"
                ropts="$reg_opts --context=$context --frame-weights=ark,t:$d/frame_weights.txt" ;;
      *) err "--regressors: unknown regressor '$init' (am, rand, am_ft, am_ctx, am_ctx_w, am_w)" ;;
    esac
    step 7 "regressor from $what" "$d/log"
    steps/train_regressor.sh "${opts[@]}" \
      --regress-opts "$ropts" --num-threads "$nj" --fbank-config conf/lmfb60.conf \
      "$am" "$reg_train" "$reg_labels" data/av/dev exp/av/dev "$d"
    local/make_vad_dir.sh "$am" "$ali" data/lang "$d/vad"
  done
fi
trained=()
for r in $regressors; do [ -s "exp/regress_$r/final.nnet" ] && trained+=("exp/regress_$r"); done
anim_reg=exp/regress_am

if run_stage 8; then
  step 8 "post-processing tuned on the dev subjects, then evaluation on the test subjects" exp/eval
  # The scales of bsc-postprocess are chosen for this face model on held-out
  # dev subjects (never the test ones); animate.sh then uses them too.
  [ "${#trained[@]}" -gt 0 ] || err "no regressor trained (run stage 7)"
  local/tune_postprocess.sh --face "$generic" exp/regress_am data/av/dev exp/av/dev exp/tune_pp
  for r in "${trained[@]}"; do cp exp/tune_pp/best.conf "$r/postprocess.conf"; done
  local/evaluate.sh --face "$generic" --train-labels scp:exp/av/train/bsc_fit.scp \
    data/av/test exp/av/test exp/eval "${trained[@]}"
  # The animating system's curves read as Oculus visemes, against the true
  # phones' visemes; the truth's own curves read the same way for scale.
  if [ -s "exp/eval/$(basename "$anim_reg")/pp+gate.ark" ]; then
    local/score_visemes.sh ark:"exp/eval/$(basename "$anim_reg")/pp+gate.ark" data/av/test/phones.ctm \
      exp/eval/visemes > /dev/null
    local/score_visemes.sh --names "$n51" scp:exp/av/test/bsc_true.scp data/av/test/phones.ctm \
      exp/eval/visemes_truth > /dev/null
    # What a text-aware tool can do: the transcripts force-aligned with the
    # GMM-HMM, each phone's viseme.
    gmm=exp/tri3; [ "$am_targets" = mono ] && gmm=exp/mono
    local/align_phones.sh data/av/test data/lang "$gmm" exp/align_av_test exp/align_av_test/phones.ctm 2>&1 |
      tail -n 1 >&2
    local/score_visemes.sh --reading-ctm exp/align_av_test/phones.ctm - data/av/test/phones.ctm \
      exp/eval/visemes_aligned > /dev/null
    echo "run.sh: visemes of $(basename "$anim_reg")+pp+gate (the truth's curves in brackets):" \
      "frame accuracy $(awk '$1 == "viseme_accuracy" { print $2 }' exp/eval/visemes/visemes.tsv)" \
      "($(awk '$1 == "viseme_accuracy" { print $2 }' exp/eval/visemes_truth/visemes.tsv)), p/b/m read as PP" \
      "$(awk '$1 == "bilabial_as_PP" { print $2 }' exp/eval/visemes/visemes.tsv)" \
      "($(awk '$1 == "bilabial_as_PP" { print $2 }' exp/eval/visemes_truth/visemes.tsv)), as Rhubarb's A" \
      "$(awk '$1 == "bilabial_as_A" { print $2 }' exp/eval/visemes/visemes.tsv)" \
      "($(awk '$1 == "bilabial_as_A" { print $2 }' exp/eval/visemes_truth/visemes.tsv)); exp/eval/visemes/confusion.png" >&2
    echo "run.sh: visemes of a forced alignment of the text ($gmm): frame accuracy" \
      "$(awk '$1 == "viseme_accuracy" { print $2 }' exp/eval/visemes_aligned/visemes.tsv), p/b/m as PP" \
      "$(awk '$1 == "bilabial_as_PP" { print $2 }' exp/eval/visemes_aligned/visemes.tsv)" >&2
  fi
  # Curves and a side-by-side video of one test utterance: prediction | truth.
  # What animate.sh writes: post-processed, with the AM's gates.
  show="$(basename "$anim_reg")"; what="$show"; tag=pp+gate
  [ -s "exp/eval/$show/$tag.ark" ] || tag=pp
  utt="$(head -n 1 data/av/test/feats.scp | awk '{ print $1 }')"
  bsc-map-names --from-names="$s32" --to-names="$n51" ark:"exp/eval/$show/$tag.ark" \
    ark:"exp/eval/$show/pp51.ark" 2> exp/eval/log/map.log
  utils/plot_bsc.sh --names "$s32" --compare scp:exp/av/test/bsc_true.scp --compare-names "$n51" \
    --labels predicted,truth --title "$utt: $what prediction ($tag) and truth" \
    ark:"exp/eval/$show/$tag.ark" "$utt" exp/eval/curves_"$utt".png 2> exp/eval/log/plot.log
  wav="$(awk -v u="$utt" '$1 == u { print $2 }' data/av/test/wav.scp)"
  # shellcheck disable=SC2086
  utils/make_video.sh $render --compare scp:exp/av/test/bsc_true.scp "$generic" \
    ark:"exp/eval/$show/pp51.ark" "$utt" "$wav" exp/eval/"$utt".mp4 2> exp/eval/log/video.log ||
    err "video failed (see exp/eval/log/video.log)"
fi

if run_stage 9; then
  # The paper's regressor, post-processed, with the AM's gates: at rest
  # where the AM hears silence, lips closed where it hears p, b, m.
  step 9 "animating real speech no model saw with $anim_reg" exp/animate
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
    local/animate.sh $render --face "$generic" "$anim_reg" "$f" "exp/animate/$u"
  done
  # No truth for real speech: closed lips in the pauses and open lips in the
  # speech that the clips' energy VAD finds, raw, post-processed, and with
  # the rest gate; on the animated clips and (quick and large) on every
  # LibriVox clip and the longest Asterisk prompts, which have the pauses
  # between sentences that short clips lack (curves only, no video).
  score_dirs=(exp/animate/*/)
  if [ "$size" != tiny ]; then
    for f in /usr/share/pocketsphinx/test/data/librivox/*.wav \
             /usr/share/asterisk/sounds/en_US_f_Allison/{demo-instruct,demo-congrats,priv-callee-options,basic-pbx-ivr-main,demo-echotest,vm-options}.wav; do
      [ -f "$f" ] || continue
      u="$(basename "$f" .wav)"
      [ -d "exp/animate/$u" ] && continue
      local/animate.sh --render false --face "$generic" "$anim_reg" "$f" "exp/animate_score/$u" 2> /dev/null ||
        err "animating $f failed (see exp/animate_score/$u/log)"
      score_dirs+=("exp/animate_score/$u/")
    done
  fi
  local/score_real.sh --face "$generic" "$anim_reg" exp/animate/real.tsv "${score_dirs[@]}" \
    > exp/animate/real.md 2> exp/animate/score_real.log || err "scoring the real clips failed (see exp/animate/score_real.log)"
  echo "run.sh: real speech, closed lips in pauses and open lips in speech (pauses from the energy VAD): exp/animate/real.md" >&2
  for d in exp/animate/*/; do
    u="$(basename "$d")"
    [ -s "$d/mouth/$u.tsv" ] || continue
    echo "run.sh: $u: $(awk 'NR > 1 { n++ } END { print n + 0 }' "$d/visemes/$u.csv") frames of visemes ($d""visemes/$u.csv)," \
      "$(wc -l < "$d/mouth/$u.tsv") mouth-shape cues ($d""mouth/$u.{tsv,json,xml}): $(cut -f 2 "$d/mouth/$u.tsv" | head -n 12 | tr '\n' ' ')..." >&2
  done
  grep '^| all ' exp/animate/real.md >&2
fi

echo "run.sh: done in $(( $(date +%s) - start_time )) s." >&2
if [ -f exp/eval/results.md ]; then
  echo "run.sh: results: $here/exp/eval/results.md; curves and video: $here/exp/eval/; animations of real speech: $here/exp/animate/*/" >&2
fi
