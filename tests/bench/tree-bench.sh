#!/usr/bin/env bash
# Benchmark of the tree stage, one thread, whole processes (/usr/bin/time -v):
#  - acc-tree-stats on 1000 copies of the 8 utterances of tests/data/gmm
#    (3,486,000 frames of 13-dim MFCCs; scp entries point at one archive, so
#    reading is cached): frames per second;
#  - build-tree with --max-leaves=2000 --thresh=0 on synthetic statistics of
#    40 phones (30,000 random triphone contexts x 3 pdf classes, 13 dims,
#    written as text by awk with means that depend on all three phones):
#    seconds and peak memory.
# Prints the median over the runs.
#   tests/bench/tree-bench.sh [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-3}
work=${BENCH_WORK:-$root/tests/bench/work}/tree
mkdir -p "$work"
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
g=$root/tests/data/gmm
t=$root/tests/data/tree

copy-feats ark:$g/feats.ark ark,scp:$work/f.ark,$work/f.scp 2>/dev/null
copy-int-vector ark:$g/ali_1.ark ark,scp:$work/a.ark,$work/a.scp 2>/dev/null
awk '{ for (i = 1; i <= 1000; i++) print "r" i "_" $0 }' $work/f.scp > $work/f1000.scp
awk '{ for (i = 1; i <= 1000; i++) print "r" i "_" $0 }' $work/a.scp | sort > $work/a1000.scp
frames=$(feat-to-len scp:$work/f1000.scp 2>/dev/null)

if [ ! -f $work/synth.acc ]; then
  # Simpler and sorted: enumerate contexts in order and keep a random 30000 of the 67240.
  awk 'BEGIN { srand(7); d = 13; p = 30000 / (41 * 40 * 41)
    for (pc = 0; pc < 3; pc++) for (l = 0; l <= 40; l++) for (c = 1; c <= 40; c++) for (r = 0; r <= 40; r++) {
      if (pc == 0) keep[l, c, r] = (rand() < p)
      if (!keep[l, c, r]) continue
      n = 5 + int(rand() * 40)
      printf "EV 4 -1 %d 0 %d 1 %d 2 %d\nGCL %d 0.01 [\n", pc, l, c, r, n
      s = ""; q = ""
      for (k = 0; k < d; k++) {
        mu = c + 0.3 * ((l * 7 + k) % 5) + 0.2 * ((r * 3 + k) % 4) + 2 * pc
        s = s " " n * mu; q = q " " n * (mu * mu + 1)
      }
      print s; print q " ]"; cnt++
    }
    print cnt > "/dev/stderr" }' > $work/body.txt 2> $work/count.txt
  { printf 'BTS %d ' "$(cat $work/count.txt)"; cat $work/body.txt; } > $work/synth.txt
  sum-tree-stats $work/synth.acc $work/synth.txt 2>/dev/null
  rm -f $work/body.txt $work/synth.txt
fi
printf '%s\n' $(seq 1 40) > $work/sets.int
awk '{ print "shared split", $0 }' $work/sets.int > $work/roots.int
cluster-phones $work/synth.acc $work/sets.int $work/q.int 2>/dev/null
compile-questions $t/topo $work/q.int $work/q.qst 2>/dev/null

measure() {  # NAME CMD...: prints median wall s and peak RSS MB
  local name=$1; shift
  local walls=() mems=()
  for ((i = 0; i < runs; i++)); do
    /usr/bin/time -v "$@" 2> $work/time.txt > /dev/null
    walls+=($(awk -F': ' '/Elapsed/ { n = split($2, a, ":"); s = 0; for (j = 1; j <= n; j++) s = s * 60 + a[j]; print s }' $work/time.txt))
    mems+=($(awk -F': ' '/Maximum resident/ { printf "%.1f", $2 / 1024 }' $work/time.txt))
  done
  local w m
  w=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  m=$(printf '%s\n' "${mems[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  echo "$name $w $m"
}
read -r _ w m <<< "$(measure acc acc-tree-stats --ci-phones=1 $g/1.mdl scp:$work/f1000.scp scp:$work/a1000.scp $work/acc.out)"
awk -v f="$frames" -v w="$w" -v m="$m" 'BEGIN { printf "acc-tree-stats: %d frames in %.2f s (median of runs): %.0f frames/s, peak %.1f MB\n", f, w, f / w, m }'
read -r _ w m <<< "$(measure build build-tree --max-leaves=2000 --thresh=0 $work/synth.acc $work/roots.int $work/q.qst $t/topo $work/tree)"
leaves=$(tree-info $work/tree 2>/dev/null | awk '/num-pdfs/ { print $2 }')
echo "build-tree: $(cat $work/count.txt) events, 2000 leaves before merging, $leaves after: ${w} s (median of runs), peak ${m} MB"
