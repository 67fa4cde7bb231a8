#!/usr/bin/env bash
# Benchmark of the transform programs, one thread, whole process
# (/usr/bin/time -v; median of the runs):
#  - gmm-est-fmllr: seconds for one speaker with 5 minutes of speech
#    (30,000 frames at 100 fps), full update, 40 iterations; at 13 dims
#    (tests/data/transform/transform_2.mdl, 182 Gaussians) and at 39 dims
#    (the features spliced +-1, a 1000-Gaussian model trained here);
#  - acc-lda: frames per second on the features spliced +-4 (117 dims,
#    the LDA+MLLT recipe's input), features read from a file;
#  - gmm-acc-mllt: frames per second at 39 dims.
# The 5 minutes are the 8 test utterances (3486 frames) repeated under
# new keys.
#   tests/bench/transform-bench.sh [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-3}
work=${BENCH_WORK:-$root/tests/bench/work}/transform
mkdir -p "$work"
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
d=$root/tests/data/transform
reps=9   # 9 x 3486 = 31374 frames
if [ ! -f "$work/ali.ark" ]; then
  copy-feats ark:$d/transform_feats.ark ark,t:$work/once.txt 2> /dev/null
  copy-int-vector ark:$d/transform_ali.ark ark,t:$work/once_ali.txt 2> /dev/null
  for ((i = 0; i < reps; i++)); do
    sed "s/^\([^ ][^ ]*\)  \[/r${i}_\1  [/" "$work/once.txt"
  done | copy-feats ark,t:- ark:$work/feats13.ark 2> /dev/null
  for ((i = 0; i < reps; i++)); do
    sed "s/^/r${i}_/" "$work/once_ali.txt"
  done | copy-int-vector ark,t:- ark:$work/ali.ark 2> /dev/null
  copy-int-vector ark:$work/ali.ark ark,t:- 2> /dev/null | awk '{ print $1 }' |
    awk 'BEGIN { printf "spk" } { printf " %s", $1 } END { print "" }' > "$work/spk2utt"
  splice-feats --left-context=1 --right-context=1 ark:$work/feats13.ark ark:$work/feats39.ark 2> /dev/null
  splice-feats --left-context=4 --right-context=4 ark:$work/feats13.ark ark:$work/feats117.ark 2> /dev/null
  gmm-init-mono --train-feats=ark:$work/feats39.ark $root/tests/data/gmm/lang/topo 39 \
    $work/0.mdl $work/tree 2> /dev/null
  gmm-acc-stats-ali $work/0.mdl ark:$work/feats39.ark ark:$work/ali.ark $work/0.acc 2> /dev/null
  gmm-est --mix-up=500 $work/0.mdl $work/0.acc $work/1.mdl 2> /dev/null
  gmm-acc-stats-ali $work/1.mdl ark:$work/feats39.ark ark:$work/ali.ark $work/1.acc 2> /dev/null
  gmm-est --mix-up=1000 $work/1.mdl $work/1.acc $work/39.mdl 2> /dev/null
fi
frames=$(feat-to-len ark:$work/feats13.ark 2> /dev/null)

# measure NAME CMD...: prints NAME, median wall s, median cpu s, peak RSS MB
measure() {
  local name=$1; shift
  local walls=() cpus=() rss=()
  for ((r = 0; r < runs; r++)); do
    /usr/bin/time -v "$@" 2> "$work/time.txt" > /dev/null ||
      { echo "$name failed:" >&2; tail -5 "$work/time.txt" >&2; exit 1; }
    walls+=("$(awk -F': ' '/Elapsed/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$work/time.txt")")
    cpus+=("$(awk -F': ' '/User time/ { u = $2 } /System time/ { s = $2 } END { print u + s }' "$work/time.txt")")
    rss+=("$(awk -F': ' '/Maximum resident/ { print $2 }' "$work/time.txt")")
  done
  med() { printf '%s\n' "$@" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
  printf '%-34s wall %7.3f s  cpu %7.3f s  peak %6.1f MB  %9.0f frames/s\n' "$name" \
    "$(med "${walls[@]}")" "$(med "${cpus[@]}")" "$(awk -v k="$(med "${rss[@]}")" 'BEGIN { print k / 1024 }')" \
    "$(awk -v f="$frames" -v w="$(med "${walls[@]}")" 'BEGIN { print (w > 0 ? f / w : 0) }')"
}
echo "transform-bench: $frames frames (one speaker, $(awk -v f="$frames" 'BEGIN { printf "%.1f", f / 6000 }') min), $runs runs, medians"
measure "gmm-est-fmllr 13-dim, 182 Gauss" gmm-est-fmllr --spk2utt=ark:$work/spk2utt \
  $d/transform_2.mdl ark:$work/feats13.ark ark:$work/ali.ark ark:/dev/null
measure "gmm-est-fmllr 39-dim, $(gmm-info $work/39.mdl 2> /dev/null | awk '/gaussians/ { print $NF }') Gauss" \
  gmm-est-fmllr --spk2utt=ark:$work/spk2utt $work/39.mdl ark:$work/feats39.ark ark:$work/ali.ark ark:/dev/null
measure "acc-lda 117-dim" acc-lda $d/transform_1.mdl ark:$work/feats117.ark ark:$work/ali.ark $work/lda.acc
measure "gmm-acc-mllt 39-dim" gmm-acc-mllt $work/39.mdl ark:$work/feats39.ark ark:$work/ali.ark $work/mllt.acc
