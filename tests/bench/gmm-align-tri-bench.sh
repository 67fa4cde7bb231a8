#!/usr/bin/env bash
# gmm-align speed with the triphone tree and model of tests/data/gmm/tri
# (239 pdfs, width-3 tree) against the 122-pdf monophone model, on the 8
# reference utterances copied 25 times (87150 frames, 13-dim MFCCs), Kaldi's
# recipe options.  Per model: the median of 5 runs of the whole process's
# frames/s (wall clock), and of the seconds spent building the graphs
# (gmm-align's own timer, from its summary line).
#   bash tests/bench/gmm-align-tri-bench.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
d=$root/tests/data/gmm
tmp=$(mktemp -d "${TMPDIR:-/tmp}/gmm-align-tri-bench.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
copy-feats ark:$d/feats.ark ark,t:$tmp/one.txt 2>/dev/null
for i in $(seq -w 1 25); do sed "s/^\([^ ]*\)  \[/\1-$i  [/" $tmp/one.txt; done > $tmp/all.txt
for i in $(seq -w 1 25); do sed "s/^\([^ ]*\) /\1-$i /" $d/text.int; done | sort > $tmp/text.int
copy-feats ark,t:$tmp/all.txt ark,scp:$tmp/feats.ark,$tmp/feats.scp 2>/dev/null
sort $tmp/feats.scp > $tmp/sorted.scp
frames=$(feat-to-len scp:$tmp/sorted.scp ark,t:- 2>/dev/null | awk '{s += $2} END {print s}')
run() {  # name tree model
  for r in 1 2 3 4 5; do
    /usr/bin/time -f "%e %M" -o $tmp/time.$1.$r gmm-align --optional-silence=1 --beam=10 \
      --retry-beam=40 --acoustic-scale=0.1 --self-loop-scale=0.1 "$2" "$3" \
      $d/lang/phones/align_lexicon.int scp:$tmp/sorted.scp ark:$tmp/text.int ark:/dev/null \
      2> $tmp/log.$1.$r
    sed -n 's/.* \([0-9.e+-]*\) s building graphs.*/\1/p' $tmp/log.$1.$r > $tmp/graph.$1.$r
  done
  g=$(cat $tmp/graph.$1.* | sort -g | sed -n 3p)
  cat $tmp/time.$1.* | sort -n | awk -v f="$frames" -v n="$1" -v g="$g" 'NR == 3 {
    printf "gmm-align %s: %d frames, median wall %.2f s, %.0f frames/s, graph building %.3f s (%.1f%%), peak RSS %d MB\n",
      n, f, $1, f / $1, g, 100 * g / $1, $2 / 1024 }'
}
run monophone $d/tree $d/1.mdl
run triphone $d/tri/tree $d/tri/1.mdl
# Graph size of the first utterance (espeak_01, 13 words) under each tree.
for m in monophone:$d/tree:$d/1.mdl triphone:$d/tri/tree:$d/tri/1.mdl; do
  IFS=: read -r n t mdl <<< "$m"
  gmm-align --verbose=2 --optional-silence=1 --beam=10 --retry-beam=40 --acoustic-scale=0.1 \
    --self-loop-scale=0.1 "$t" "$mdl" $d/lang/phones/align_lexicon.int ark:$d/feats.ark \
    ark:$d/text.int ark:/dev/null 2>&1 | grep -m1 'Graph:' | sed "s/.*Graph:/$n graph of espeak_01:/"
done
