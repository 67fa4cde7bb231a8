#!/usr/bin/env bash
# Writes the inputs of the nnet-train-smbr golden tests from tests/data/nnet
# with lipkit's own programs (run from the top of the tree after `make`):
# a transition model of three one-state phones whose pdfs 0, 1, 2 are the
# classes of nnet/ali*.ark, the phone sequences of those alignments (runs of
# a class collapsed, phone = class + 1), and bad-input copies.
set -euo pipefail
d=tests/data/seq
n=tests/data/nnet
bin/gmm-init-mono $d/topo 8 $d/trans.mdl $d/tree 2> /dev/null
rm -f $d/tree
to_phones() {
  awk '{ printf "%s", $1; prev = -1
         for (i = 2; i <= NF; i++) if ($i != prev) { printf " %d", $i + 1; prev = $i }
         print "" }' "$1"
}
to_phones $n/ali.ark > $d/phones.txt
# Targets of the wrong length: the second held-out utterance 10 frames short.
awk 'NR == 2 { NF -= 10 } { print }' $n/ali_cv.ark > $d/ali_cv_short.ark
# A pdf id out of range (3 of 3 pdfs) in the first held-out utterance.
awk 'NR == 1 { $5 = 3 } { print }' $n/ali_cv.ark > $d/ali_cv_badpdf.ark
# Pdf frame counts of the training alignments (the prior), a Kaldi text vector.
awk '{ for (i = 2; i <= NF; i++) c[$i]++ } END { printf " [ %d %d %d ]\n", c[0], c[1], c[2] }' \
  $n/ali.ark > $d/pdf_counts.vec
