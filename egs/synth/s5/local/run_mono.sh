#!/usr/bin/env bash
# local/run_mono.sh: the monophone stage on the synthetic corpus, scored
# against the engines' phone timings on the test voices.
#   cd egs/synth/s5 && . ./path.sh && local/run_mono.sh [stage]
# Prints the share of true phone boundaries within 10/20/40 ms of the
# alignment of data/test by exp/mono, and the frame phone accuracy.
set -euo pipefail
stage=${1:-0}
nj=2
if [ "$stage" -le 0 ]; then
  local/make_corpus.sh --nj "$nj" corpus data
  local/prepare_dict.sh data/{train,dev,test}/text data/local/dict
  utils/prepare_lang.sh data/local/dict '<unk>' data/local/lang_tmp data/lang
fi
if [ "$stage" -le 1 ]; then
  for s in train test; do
    compute-mfcc --dither=0 "scp:data/$s/wav.scp" "ark,scp:$PWD/data/$s/feats.ark,data/$s/feats.scp"
    compute-cmvn-stats "--spk2utt=ark:data/$s/spk2utt" "scp:data/$s/feats.scp" \
      "ark,scp:$PWD/data/$s/cmvn.ark,data/$s/cmvn.scp"
  done
fi
if [ "$stage" -le 2 ]; then
  steps/train_mono.sh --nj "$nj" --totgauss 1000 data/train data/lang exp/mono
fi
if [ "$stage" -le 3 ]; then
  steps/align_si.sh --nj "$nj" data/test data/lang exp/mono exp/mono_ali_test
  gunzip -c exp/mono_ali_test/ali.*.gz |
    ali-to-phones --ctm-output exp/mono/final.mdl ark:- exp/mono_ali_test/hyp.ctm
  local/compare_alignments.pl --phones data/lang/phones.txt data/test/phones.ctm \
    exp/mono_ali_test/hyp.ctm
fi
