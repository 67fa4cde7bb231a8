#!/usr/bin/env bash
# Benchmark: nnet-regress on the paper's acoustic model (40 bins x 21 frames,
# conv 128 of 21x8, 5 x 1024 SELU, 512 linear bottleneck, softmax over the
# senones) with 32 BSC targets, one thread.  Compares, per training epoch:
#   head only, frozen-part outputs cached (the default),
#   head only, frozen part recomputed every epoch (--cache-mb=0),
#   --unfreeze-top=1 (bottleneck + head on the cached 1024-dim activations),
#   --random-init=true (every layer trained),
# and the one-off pass through the frozen part that fills the cache.
# Prints frames/s (median over epochs 2..N of each run) and peak memory.
#   tests/bench/nnet-regress-bench.sh [frames] [epochs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
frames=${1:-6000}
epochs=${2:-3}
senones=2000
work=${BENCH_WORK:-$root/tests/bench/work}/nnet-regress
mkdir -p "$work"
bin="$root/bin"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

# Random features and targets (utterances of 500 frames, binary archives):
# the arithmetic does not depend on the values.
feats="$work/feats_$frames.ark" bsc="$work/bsc_$frames.ark"
if [ ! -f "$feats" ] || [ ! -f "$bsc" ]; then
  python3 - "$feats" "$bsc" "$frames" <<'PY'
import random, struct, sys
feats, bsc, frames = sys.argv[1], sys.argv[2], int(sys.argv[3])
rng = random.Random(0)
def mat(f, key, rows, cols, gen):
    f.write(key + b' \0BFM \x04' + struct.pack('<i', rows) + b'\x04' + struct.pack('<i', cols))
    f.write(struct.pack('<%df' % (rows * cols), *[gen() for _ in range(rows * cols)]))
with open(feats, 'wb') as f, open(bsc, 'wb') as b:
    u = 0
    while frames > 0:
        n = min(500, frames); frames -= n
        key = b'utt%04d' % u
        mat(f, key, n, 40, lambda: rng.gauss(0, 1))
        mat(b, key, n, 32, lambda: rng.random())
        u += 1
PY
fi
# The paper's network over $senones outputs.
"$root/utils/make_am_proto.sh" $senones > "$work/am.proto"
"$bin/nnet-init" --seed=1 "$work/am.proto" "$work/am.nnet" 2>/dev/null

median() { sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
echo "nnet-regress-bench: $frames frames (2 utterances held out), 32 targets, 1 thread, $epochs epochs per run"
run() {
  local name=$1; shift
  local log="$work/$name.log"
  /usr/bin/time -v "$bin/nnet-regress" --held-out-utts=2 --max-iters="$epochs" \
    --min-iters="$epochs" "$@" "$work/am.nnet" "ark:$feats" "ark:$bsc" "$work/$name.nnet" \
    > /dev/null 2> "$log"
  local fps mem cache
  fps=$(sed -n 's/.*Epoch \([0-9]*\): training MAE.*(\([0-9]*\) frames\/s).*/\1 \2/p' "$log" |
        awk '$1 > 1 || n == 0 { print $2 } { n++ }' | median)
  mem=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$log")
  cache=$(sed -n 's/.*Cached \([0-9]*\) training and \([0-9]*\) held-out frames of dim \([0-9]*\) in \([0-9.e-]*\) s.*/\1 \2 \3 \4/p' "$log" |
          awk '{ printf "cache fill %d frames/s (dim %d), ", ($1 + $2) / $4, $3 }')
  printf '  %-24s %s%8s training frames/s per epoch, peak RSS %d MB\n' "$name" "$cache" "$fps" $((mem / 1024))
}
run head-cached
run head-recomputed --cache-mb=0
run unfreeze-top-1 --unfreeze-top=1
run random-init --random-init=true
