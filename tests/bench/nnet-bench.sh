#!/usr/bin/env bash
# Benchmark: training and inference speed of the paper's acoustic model
# (40 log mel bins x 21 frames; conv 128 filters of 21x8, stride 1 along
# frequency = 33 positions; 5 x 1024 SELU; linear bottleneck 512; softmax
# over the senones; minibatch 256), at 1 and 2 threads, against the same
# network in PyTorch (Debian's python3-torch) in the same run when it is
# installed.  Prints frames/s (median of the runs), the ratios, and the
# FLOP rate reached against the measured SGEMM peak.
# OpenBLAS picks its kernels from OPENBLAS_CORETYPE; both programs use
# OpenBLAS, so each kernel set in BENCH_BLAS_CORETYPES (default: the
# environment's, and SkylakeX where the CPU has AVX-512) is measured for
# both.  "env" means OPENBLAS_CORETYPE as the caller has it.
#   tests/bench/nnet-bench.sh [senones] [frames] [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
here="$root/tests/bench"
senones=${1:-8000}
frames=${2:-15360}
runs=${3:-3}
work=${BENCH_WORK:-$root/tests/bench/work}/nnet
mkdir -p "$work"
bin="$root/bin"
PY=/usr/bin/python3

median() { sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }

# Random features (utterances of 500 frames) and random senone targets: the
# arithmetic does not depend on the values.
feats="$work/feats_${frames}.ark" ali="$work/ali_${frames}_${senones}.ark"
if [ ! -f "$feats" ] || [ ! -f "$ali" ]; then
  $PY - "$feats" "$ali" "$frames" "$senones" <<'PY'
import random, struct, sys
feats, ali, frames, senones = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
rng = random.Random(0)
with open(feats, 'wb') as f, open(ali, 'w') as a:
    u = 0
    while frames > 0:
        n = min(500, frames); frames -= n
        data = struct.pack('<%df' % (n * 40), *[rng.gauss(0, 1) for _ in range(n * 40)])
        f.write(b'utt%04d \0BFM \x04' % u + struct.pack('<i', n) + b'\x04' + struct.pack('<i', 40) + data)
        a.write('utt%04d %s\n' % (u, ' '.join(str(rng.randrange(senones)) for _ in range(n))))
        u += 1
PY
fi
# The paper's network over $senones outputs.
"$root/utils/make_am_proto.sh" $senones > "$work/am.proto"
"$bin/nnet-init" --print-args=false --seed=1 "$work/am.proto" "$work/am.nnet" 2>/dev/null
gcc -O2 -o "$work/sgemm-peak" "$here/sgemm-peak.c" -lopenblas

# Multiply-adds per frame, forward: conv, 5 affine, bottleneck, output.
fwd_macs=$(( 33*128*168 + 4224*1024 + 4*1024*1024 + 1024*512 + 512*senones ))
bn_macs=$(( fwd_macs - 512*senones ))
# Training: forward, input derivatives (none for the first layer), weight
# gradients; 2 FLOPs per multiply-add.
train_flops=$(( 2 * (3*fwd_macs - 33*128*168) ))

have_torch=false
if $PY -c 'import torch' 2>/dev/null; then have_torch=true; fi
echo "nnet-bench: $frames frames, $senones senones, minibatch 256, median of $runs runs"
echo "  training: $((train_flops/1000)) kFLOP/frame; forward to the bottleneck: $((2*bn_macs/1000)) kFLOP/frame"
cd "$work"
default_cores="env"
grep -q avx512bw /proc/cpuinfo && default_cores="env SkylakeX"
env_core=${OPENBLAS_CORETYPE:-}
for core in ${BENCH_BLAS_CORETYPES:-$default_cores}; do
if [ "$core" = env ]; then
  if [ -n "$env_core" ]; then export OPENBLAS_CORETYPE="$env_core"; else unset OPENBLAS_CORETYPE; fi
else
  export OPENBLAS_CORETYPE="$core"
fi
echo "OpenBLAS kernels: OPENBLAS_CORETYPE=${OPENBLAS_CORETYPE:-(unset)}"
for t in 1 2; do
  export OMP_NUM_THREADS=$t OPENBLAS_NUM_THREADS=$t MKL_NUM_THREADS=$t OMP_WAIT_POLICY=PASSIVE
  peak=$(for r in 1 2 3; do "$work/sgemm-peak" 1024 9 "$t"; done | median)
  tr=() fw=() fwp=() ptr=() pfw=() fw8=()
  for r in $(seq "$runs"); do
    "$bin/nnet-train-frame" --print-args=false --num-threads=$t --max-iters=1 \
      --minibatch-size=256 --learn-rate=1e-5 --momentum=0.9 \
      am.nnet "ark:$feats" "ark:$ali" trained.nnet 2> train.log
    tr+=("$(sed -n 's/.*Epoch 1: .* (\([0-9]*\) frames\/s).*/\1/p' train.log)")
    s=$(date +%s.%N)
    "$bin/nnet-forward" --print-args=false --num-threads=$t --num-components=15 \
      am.nnet "ark:$feats" ark:/dev/null 2> forward.log
    e=$(date +%s.%N)
    fwp+=("$(awk -v s="$s" -v e="$e" -v n="$frames" 'BEGIN{printf "%.0f", n/(e-s)}')")
    fw+=("$(sed -n 's/.*frames, \([0-9]*\) frames\/s in the network.*/\1/p' forward.log)")
    if [ "$t" = 1 ]; then
      "$bin/nnet-forward" --print-args=false --int8 --num-components=15 \
        am.nnet "ark:$feats" ark:/dev/null 2> forward8.log
      fw8+=("$(sed -n 's/.*frames, \([0-9]*\) frames\/s in the network.*/\1/p' forward8.log)")
    fi
    if $have_torch; then
      out=$($PY "$here/nnet-peer.py" "$t" "$senones" $((frames / 256)))
      ptr+=("$(echo "$out" | awk '/^train/{print $2}')")
      pfw+=("$(echo "$out" | awk '/^forward/{print $2}')")
    fi
  done
  mtr=$(printf '%s\n' "${tr[@]}" | median)
  mfw=$(printf '%s\n' "${fw[@]}" | median)
  mfwp=$(printf '%s\n' "${fwp[@]}" | median)
  gf=$(awk -v f="$mtr" -v fl="$train_flops" 'BEGIN{printf "%.1f", f*fl/1e9}')
  echo "threads $t: sgemm peak $peak GFLOP/s (1024^3)"
  echo "  lipkit  train   $mtr frames/s  ($gf GFLOP/s, $(awk -v a="$gf" -v b="$peak" 'BEGIN{printf "%.0f", 100*a/b}')% of sgemm peak)   runs: ${tr[*]}"
  echo "  lipkit  forward $mfw frames/s to the bottleneck (in the network; whole process incl. model load and I/O: $mfwp)   runs: ${fw[*]}"
  if [ "$t" = 1 ]; then
    mfw8=$(printf '%s\n' "${fw8[@]}" | median)
    echo "  lipkit  forward --int8 $mfw8 frames/s to the bottleneck ($(grep -o '[a-zA-Z0-9 -]* kernel' forward8.log | head -1))   runs: ${fw8[*]}"
  fi
  if $have_torch; then
    mptr=$(printf '%s\n' "${ptr[@]}" | median)
    mpfw=$(printf '%s\n' "${pfw[@]}" | median)
    echo "  pytorch train   $mptr frames/s   runs: ${ptr[*]}"
    echo "  pytorch forward $mpfw frames/s to the bottleneck (in memory)   runs: ${pfw[*]}"
    echo "  ratio lipkit/pytorch: train $(awk -v a="$mtr" -v b="$mptr" 'BEGIN{printf "%.2f", a/b}')x, forward $(awk -v a="$mfw" -v b="$mpfw" 'BEGIN{printf "%.2f", a/b}')x$([ "$t" = 1 ] && awk -v a="$mfw8" -v b="$mpfw" 'BEGIN{printf ", forward --int8 %.2fx", a/b}')"
  else
    echo "  pytorch: python3-torch not installed; peer not run (DESIGN.md states ~850 frames/s on 1 thread, 1100-1400 on 2)"
  fi
done
done
