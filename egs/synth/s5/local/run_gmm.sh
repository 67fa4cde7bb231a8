#!/usr/bin/env bash
# local/run_gmm.sh: the GMM-HMM stages of section 3.1 on the synthetic
# corpus (monophones from a flat start, delta triphones, LDA+MLLT, SAT with
# fMLLR), each stage's alignments from the previous model, and every stage
# scored against the engines' phone timings on the test voices (never seen
# in training): the share of true phone boundaries within 10/20/40 ms and
# frame phone accuracy. Writes exp/gmm_scores.tsv and prints it.
#   cd egs/synth/s5 && . ./path.sh && local/run_gmm.sh --hours 1
set -euo pipefail
stage=0
nj=2
cmd=utils/run.pl
hours=1
num_speakers=40
seed=1
corpus=corpus_gmm
data=data_gmm
exp=exp_gmm
mono_gauss=1000
tri1_leaves=400
tri1_gauss=3000
tri2_leaves=600
tri2_gauss=5000
tri3_leaves=800
tri3_gauss=7000
mono_iters=40
learn_prons=true
prons_min_count=2
tri_iters=35
usage="Usage: local/run_gmm.sh [options]
Options (defaults in brackets):
  --stage N          0 corpus and lang, 1 features, 2 mono, 3 tri1, 4 tri2 (LDA+MLLT),
                     5 tri3 (SAT), 6 scores [$stage]
  --nj N             parallel jobs [$nj]
  --cmd CMD          job runner [$cmd]
  --hours H          training corpus size in hours [$hours]
  --num-speakers N   voices (every 10th from the 2nd is a test voice) [$num_speakers]
  --seed N           corpus seed [$seed]
  --corpus D --data D --exp D   where the audio, data dirs and models go [$corpus $data $exp]
  --tri1-leaves N --tri1-gauss N  (likewise tri2, tri3; --mono-gauss N)
  --learn-prons true|false  add the pronunciations the engines used in training
                     utterances to the lexicon (local/learn_prons.pl) [$learn_prons]
  --prons-min-count N  times a variant must be seen [$prons_min_count]
  --mono-iters N --tri-iters N    EM iterations [$mono_iters $tri_iters]; the triphone
                     stages realign at 2/7, 4/7 and 6/7 of them, as Kaldi's 10 20 30 of 35
e.g.: local/run_gmm.sh --hours 0.2 --num-speakers 20"
. utils/parse_options.sh
if [ $# -ne 0 ]; then printf '%s\n' "$usage" >&2; exit 1; fi

start=$(date +%s)
stamp() { echo "local/run_gmm.sh: $* ($(( $(date +%s) - start )) s elapsed)"; }

if [ "$stage" -le 0 ]; then
  stamp "stage 0: a $hours-hour corpus of $num_speakers voices in $corpus, data dirs in $data"
  local/make_corpus.sh --nj "$nj" --seed "$seed" --num-speakers "$num_speakers" --hours "$hours" \
    "$corpus" "$data"
  local/prepare_dict.sh "$data"/{train,dev,test}/text "$data/local/dict"
  if $learn_prons; then
    local/learn_prons.pl --min-count "$prons_min_count" "$data/local/dict/lexicon.txt" \
      "$data/train/text" "$data/train/phones.ctm" > "$data/local/dict/lexicon_learnt.txt"
    mv "$data/local/dict/lexicon_learnt.txt" "$data/local/dict/lexicon.txt"
  fi
  utils/prepare_lang.sh "$data/local/dict" '<unk>' "$data/local/lang_tmp" "$data/lang"
fi
if [ "$stage" -le 1 ]; then
  stamp "stage 1: MFCC and per-speaker CMVN (logs: $exp/make_mfcc/)"
  mkdir -p "$exp/make_mfcc"
  case "$data" in /*) absdata=$data ;; *) absdata=$PWD/$data ;; esac
  for s in train test; do
    compute-mfcc --dither=0 "scp:$data/$s/wav.scp" \
      "ark,scp:$absdata/$s/feats.ark,$data/$s/feats.scp" 2> "$exp/make_mfcc/mfcc_$s.log"
    compute-cmvn-stats "--spk2utt=ark:$data/$s/spk2utt" "scp:$data/$s/feats.scp" \
      "ark,scp:$absdata/$s/cmvn.ark,$data/$s/cmvn.scp" 2> "$exp/make_mfcc/cmvn_$s.log"
  done
fi
opts=(--nj "$nj" --cmd "$cmd")
tri_opts=(--num-iters "$tri_iters" --max-iter-inc $((tri_iters * 25 / 35))
          --realign-iters "$((tri_iters * 10 / 35)) $((tri_iters * 20 / 35)) $((tri_iters * 30 / 35))")
if [ "$stage" -le 2 ]; then
  stamp "stage 2: monophones (logs: $exp/mono/log/)"
  steps/train_mono.sh "${opts[@]}" --num-iters "$mono_iters" \
    --max-iter-inc $((mono_iters * 3 / 4)) --totgauss "$mono_gauss" "$data/train" "$data/lang" "$exp/mono"
  steps/align_si.sh "${opts[@]}" "$data/train" "$data/lang" "$exp/mono" "$exp/mono_ali"
fi
if [ "$stage" -le 3 ]; then
  stamp "stage 3: delta triphones (logs: $exp/tri1/log/)"
  steps/train_deltas.sh "${opts[@]}" "${tri_opts[@]}" "$tri1_leaves" "$tri1_gauss" "$data/train" "$data/lang" \
    "$exp/mono_ali" "$exp/tri1"
  steps/align_si.sh "${opts[@]}" "$data/train" "$data/lang" "$exp/tri1" "$exp/tri1_ali"
fi
if [ "$stage" -le 4 ]; then
  stamp "stage 4: LDA+MLLT triphones (logs: $exp/tri2/log/)"
  steps/train_lda_mllt.sh "${opts[@]}" "${tri_opts[@]}" "$tri2_leaves" "$tri2_gauss" "$data/train" "$data/lang" \
    "$exp/tri1_ali" "$exp/tri2"
  steps/align_si.sh "${opts[@]}" "$data/train" "$data/lang" "$exp/tri2" "$exp/tri2_ali"
fi
if [ "$stage" -le 5 ]; then
  stamp "stage 5: speaker-adaptive training (logs: $exp/tri3/log/)"
  steps/train_sat.sh "${opts[@]}" "${tri_opts[@]}" "$tri3_leaves" "$tri3_gauss" "$data/train" "$data/lang" \
    "$exp/tri2_ali" "$exp/tri3"
  steps/align_fmllr.sh "${opts[@]}" "$data/train" "$data/lang" "$exp/tri3" "$exp/tri3_ali"
fi
if [ "$stage" -le 6 ]; then
  stamp "stage 6: aligning the test voices with every stage and scoring against the true timings"
  # Test data are split by speaker: no more jobs than test voices.
  nspk=$(wc -l < "$data/test/spk2utt")
  test_opts=(--nj $((nj < nspk ? nj : nspk)) --cmd "$cmd")
  printf 'stage\tpdfs\tgaussians\twithin_10ms\twithin_20ms\twithin_40ms\tframe_phone_acc\n' > "$exp/gmm_scores.tsv"
  for m in mono tri1 tri2 tri3; do
    out=$exp/${m}_ali_test
    if [ "$m" = tri3 ]; then
      steps/align_fmllr.sh "${test_opts[@]}" "$data/test" "$data/lang" "$exp/$m" "$out"
    else
      steps/align_si.sh "${test_opts[@]}" "$data/test" "$data/lang" "$exp/$m" "$out"
    fi
    gunzip -c "$out"/ali.*.gz | ali-to-phones --ctm-output "$exp/$m/final.mdl" ark:- "$out/hyp.ctm"
    local/compare_alignments.pl --phones "$data/lang/phones.txt" "$data/test/phones.ctm" \
      "$out/hyp.ctm" > "$out/score.txt"
    info=$(gmm-info "$exp/$m/final.mdl" 2>/dev/null)
    awk -v m="$m" -v p="$(echo "$info" | awk '/number of pdfs/ {print $NF}')" \
        -v g="$(echo "$info" | awk '/number of gaussians/ {print $NF}')" '
      /boundaries within/ { gsub(/[%,]/, ""); w10 = $5; w20 = $8; w40 = $11 }
      /frame phone accuracy/ { gsub(/%/, ""); acc = $4 }
      END { printf "%s\t%s\t%s\t%s\t%s\t%s\t%s\n", m, p, g, w10, w20, w40, acc }' \
      "$out/score.txt" >> "$exp/gmm_scores.tsv"
  done
  column -t "$exp/gmm_scores.tsv"
fi
stamp "done"
