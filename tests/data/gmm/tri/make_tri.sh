#!/usr/bin/env bash
# Regenerates the triphone test data in this directory from the monophone
# model and alignments of tests/data/gmm with lipkit's own programs (run
# from the repository root after `make`):
#   bash tests/data/gmm/tri/make_tri.sh
# tree and 0.mdl come from make_tri.py (a hand-designed tree; each pdf
# starts as the monophone pdf of its phone and state), then one EM pass on
# the converted monophone alignments gives 1.mdl, and gmm-align with the
# triphone tree gives ali_1.ark; compile-train-graphs gives graphs.ark.
set -euo pipefail
cd "$(dirname "$0")"
export PATH="$(cd ../../../.. && pwd)/bin:$PATH"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -c 'print("[ " + " ".join(["0"] * 122) + " ]")' > "$tmp/zero.occs"
gmm-mixup --binary=false ../1.mdl "$tmp/zero.occs" "$tmp/mono.txt"
python3 make_tri.py "$tmp/mono.txt" ../lang/phones.txt tree "$tmp/0.txt"
python3 -c 'import sys; n=int(sys.argv[1]); print("[ " + " ".join(["0"] * n) + " ]")' \
  "$(grep -o '<NUMPDFS> [0-9]*' "$tmp/0.txt" | cut -d' ' -f2)" > "$tmp/zero_tri.occs"
gmm-mixup "$tmp/0.txt" "$tmp/zero_tri.occs" 0.mdl
convert-ali ../1.mdl 0.mdl tree ark:../ali_1.ark ark:ali_0.ark
gmm-acc-stats-ali 0.mdl ark:../feats.ark ark:ali_0.ark "$tmp/0.acc"
gmm-est --min-gaussian-occupancy=3 --write-occs=1.occs 0.mdl "$tmp/0.acc" 1.mdl
gmm-align --optional-silence=1 --beam=10 --retry-beam=40 --acoustic-scale=0.1 \
  --self-loop-scale=0.1 tree 1.mdl ../lang/phones/align_lexicon.int \
  ark:../feats.ark ark:../text.int ark:ali_1.ark
# Graphs of the 8 utterances that have features.
feat-to-len ark:../feats.ark ark,t:- | awk 'NR == FNR { k[$1] = 1; next } $1 in k' - ../text.int > "$tmp/text.int"
compile-train-graphs --optional-silence=1 tree 1.mdl ../lang/phones/align_lexicon.int \
  ark:"$tmp/text.int" ark:graphs.ark
