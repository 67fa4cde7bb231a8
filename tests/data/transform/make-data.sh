#!/usr/bin/env bash
# Regenerates the derived inputs of the transform programs' golden tests with
# lipkit's own programs (run from the repository root after `make`):
#   bash tests/data/transform/make-data.sh
# transform_1.mdl, transform_feats.ark, transform_ali.ark and
# transform_feats_short.ark are copies of tests/data/gmm/{1.mdl,feats.ark,
# ali_1.ark,feats_short.ark}; everything else is made here.
set -euo pipefail
cd "$(dirname "$0")"
export PATH="$(cd ../../.. && pwd)/bin:$PATH"
printf 'espeak espeak_01 espeak_01_padded espeak_02 espeak_03 espeak_04\nlv lv_0870 lv_0880 lv_0890\n' > transform_spk2utt
awk '{for (i = 2; i <= NF; i++) print $i, $1}' transform_spk2utt > transform_utt2spk
# A model with about two Gaussians per pdf, so that the MLLT and fMLLR
# statistics see component posteriors.
gmm-acc-stats-ali transform_1.mdl ark:transform_feats.ark ark:transform_ali.ark transform_1.acc
gmm-est --mix-up=244 --min-gaussian-occupancy=3 transform_1.mdl transform_1.acc transform_2.mdl
rm -f transform_1.acc
acc-lda transform_1.mdl 'ark:splice-feats --left-context=1 --right-context=1 ark:transform_feats.ark ark:- |' \
  ark:transform_ali.ark transform_lda.acc
est-lda --dim=13 transform_lda.mat transform_lda.acc
gmm-acc-mllt transform_2.mdl ark:transform_feats.ark ark:transform_ali.ark transform_mllt.acc
est-mllt transform_mllt.mat transform_mllt.acc
