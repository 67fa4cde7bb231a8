#!/usr/bin/env bash
# gmm-align speed: frames per second of forced alignment (graph building,
# likelihoods and Viterbi) on the 8 reference utterances copied 25 times
# (87150 frames, 13-dim MFCCs, the 122-pdf monophone model of tests/data/gmm),
# Kaldi's recipe options.  Prints the median of 5 runs.
#   bash tests/bench/gmm-align-bench.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
d=$root/tests/data/gmm
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gmm-align-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
copy-feats ark:$d/feats.ark ark,t:$tmp/one.txt 2>/dev/null
for i in $(seq -w 1 25); do sed "s/^\([^ ]*\)  \[/\1-$i  [/" $tmp/one.txt; done > $tmp/all.txt
for i in $(seq -w 1 25); do sed "s/^\([^ ]*\) /\1-$i /" $d/text.int; done | sort > $tmp/text.int
copy-feats ark,t:$tmp/all.txt ark,scp:$tmp/feats.ark,$tmp/feats.scp 2>/dev/null
sort $tmp/feats.scp > $tmp/sorted.scp
frames=$(feat-to-len scp:$tmp/sorted.scp ark,t:- 2>/dev/null | awk '{s += $2} END {print s}')
for r in 1 2 3 4 5; do
  /usr/bin/time -f "%e %M" -o $tmp/time.$r gmm-align --optional-silence=1 --beam=10 \
    --retry-beam=40 --acoustic-scale=0.1 --self-loop-scale=0.1 $d/tree $d/1.mdl \
    $d/lang/phones/align_lexicon.int scp:$tmp/sorted.scp ark:$tmp/text.int ark:/dev/null 2>/dev/null
done
cat $tmp/time.* | sort -n | awk -v f="$frames" 'NR == 3 {
  printf "gmm-align: %d frames, median wall %.2f s, %.0f frames/s, peak RSS %d MB\n", f, $1, f / $1, $2 / 1024 }'
