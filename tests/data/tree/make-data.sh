#!/usr/bin/env bash
# Regenerates the inputs of the decision-tree programs' golden tests from
# ../gmm (features, the 1.mdl alignments, the lang directory) with lipkit's
# own programs (run from the repository root after `make`):
#   bash tests/data/tree/make-data.sh
# They are inputs of later steps, not reference outputs.
set -euo pipefail
cd "$(dirname "$0")"
export PATH="$(cd ../../.. && pwd)/bin:$PATH"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
g=../gmm
cp $g/lang/topo topo
cp $g/lang/phones/sets.int sets.int
awk '{print "shared split", $0}' sets.int > roots.int   # as prepare_lang.sh writes it
copy-feats ark:$g/feats.ark ark,scp:$tmp/f.ark,$tmp/f.scp
grep -E '^(espeak_01|espeak_02) ' $tmp/f.scp > $tmp/1.scp
grep -E '^lv_0880 ' $tmp/f.scp > $tmp/2.scp
cat $tmp/1.scp $tmp/2.scp > $tmp/all.scp
acc-tree-stats --ci-phones=1 $g/1.mdl scp:$tmp/1.scp ark:$g/ali_1.ark treeacc.1
acc-tree-stats --ci-phones=1 $g/1.mdl scp:$tmp/2.scp ark:$g/ali_1.ark treeacc.2
acc-tree-stats --ci-phones=1 $g/1.mdl scp:$tmp/all.scp ark:$g/ali_1.ark treeacc
cluster-phones treeacc sets.int questions.int
compile-questions topo questions.int questions.qst
build-tree --max-leaves=100 --thresh=50 treeacc roots.int questions.qst topo tree
