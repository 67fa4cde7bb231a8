#!/usr/bin/env bash
# Regenerates the models, alignments and statistics in this directory with
# lipkit's own programs (run from the repository root after `make`):
#   bash tests/data/gmm/make_models.sh
# They are inputs of the golden tests of the GMM programs, not references.
set -euo pipefail
cd "$(dirname "$0")"
export PATH="$(cd ../../.. && pwd)/bin:$PATH"
lex=lang/phones/align_lexicon.int
gmm-init-mono --train-feats=ark:feats.ark lang/topo 13 0.mdl tree
align-equal tree 0.mdl $lex ark:feats.ark ark:text.int ark:ali_equal.ark || true
gmm-acc-stats-ali 0.mdl ark:feats.ark ark:ali_equal.ark 0.acc
head -n 5 text.int > text_a.int
tail -n +6 text.int > text_b.int
align-equal --max-fail-frac=1 tree 0.mdl $lex ark:feats.ark ark:text_a.int ark:ali_a.ark
align-equal --max-fail-frac=1 tree 0.mdl $lex ark:feats.ark ark:text_b.int ark:ali_b.ark
gmm-acc-stats-ali --max-fail-frac=1 0.mdl ark:feats.ark ark:ali_a.ark 0.1.acc
gmm-acc-stats-ali --max-fail-frac=1 0.mdl ark:feats.ark ark:ali_b.ark 0.2.acc
rm -f text_a.int text_b.int ali_a.ark ali_b.ark
gmm-est --min-gaussian-occupancy=3 0.mdl 0.acc 1.mdl
gmm-align --optional-silence=1 --beam=10 --retry-beam=40 --acoustic-scale=0.1 \
  --self-loop-scale=0.1 --max-fail-frac=0.5 tree 1.mdl $lex ark:feats.ark \
  ark:text.int ark:ali_1.ark
