#!/usr/bin/env bash
# Benchmark: live lip sync (online-animate) with the paper-size regressor
# (21 x 40 input, conv 128 of 21x8, 5 x 1024 SELU, 512 bottleneck, 32
# outputs; random weights: the arithmetic does not depend on them) and the
# quick recipe's size (conv 64, 5 x 512), on one core, fed 10 ms pieces of a
# 60 s recording: compute time per piece (p50, p99: the log line of
# online-animate), real-time factor, peak memory (/usr/bin/time), and the
# offline pipe's throughput (compute-lmfb | nnet-forward | bsc-postprocess)
# on the same audio.  Median of the runs.
#   tests/bench/online-bench.sh [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-3}
work=${BENCH_WORK:-$root/tests/bench/work}/online
bin="$root/bin"
mkdir -p "$work"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
median() { sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }
# 60 s of speech: the test recordings, repeated.
wav="$work/speech60.wav"
if [ ! -s "$wav" ]; then
  d="$root/tests/data/wav"
  sox $(for _ in 1 2 3 4 5 6; do echo "$d/espeak_01.wav $d/espeak_02.wav $d/espeak_03.wav $d/lv_0880.wav"; done) \
    -r 16000 -c 1 "$work/long.wav"
  sox "$work/long.wav" "$wav" trim 0 60
fi
dur=$(soxi -D "$wav")
for size in paper quick; do
  dir="$work/regressor_$size"
  mkdir -p "$dir"
  if [ $size = paper ]; then opts=(); else opts=(--conv-filters 64 --hidden-dim 512); fi
  "$root/utils/make_am_proto.sh" "${opts[@]}" 32 | grep -v '<Softmax>' > "$dir/proto"
  "$bin/nnet-init" --print-args=false --seed=1 "$dir/proto" "$dir/final.nnet" 2> /dev/null
  cp "$root/tests/data/online/regressor/fbank.conf" "$dir/"
  cp "$root/conf/bsc_names_speech32.txt" "$dir/target_names.txt"
  printf -- '--median-window=5\n--bias-window=0\n' > "$dir/postprocess.conf"
  for prec in float int8 int8-chunk2; do
  p50=() p99=() rtf=() mem=() off=()
  for r in $(seq "$runs"); do
    /usr/bin/time -f '%M' -o "$work/mem" "$bin/online-animate" --chunk-ms=10 --output-format=jsonl \
      --int8=$([ $prec = float ] && echo false || echo true) \
      --frames-per-chunk=$([ $prec = int8-chunk2 ] && echo 2 || echo 1) "$dir" "$wav" /dev/null 2> "$work/log"
    line=$(grep 'Wrote' "$work/log")
    p50+=("$(echo "$line" | sed -n 's/.*p50 \([0-9.e-]*\) ms.*/\1/p')")
    p99+=("$(echo "$line" | sed -n 's/.*p99 \([0-9.e-]*\) ms.*/\1/p')")
    rtf+=("$(echo "$line" | sed -n 's/.*(\([0-9.]*\)x real time).*/\1/p')")
    mem+=("$(tail -1 "$work/mem")")
    echo "u $wav" > "$work/wav.scp"
    s=$(date +%s.%N)
    "$bin/compute-lmfb" --config="$dir/fbank.conf" scp:"$work/wav.scp" ark:- 2> /dev/null |
      "$bin/nnet-forward" --int8=$([ $prec = float ] && echo false || echo true) "$dir/final.nnet" ark:- ark:- 2> /dev/null |
      "$bin/bsc-postprocess" --config="$dir/postprocess.conf" --names="$dir/target_names.txt" ark:- ark:/dev/null 2> /dev/null
    e=$(date +%s.%N)
    off+=("$(awk -v s="$s" -v e="$e" -v d="$dur" 'BEGIN{printf "%.1f", d/(e-s)}')")
  done
  look=$(sed -n 's/.*look-ahead \([0-9.]*\) ms.*/\1/p' "$work/log")
  echo "online-bench $size-size regressor, $prec ($("$bin/nnet-info" "$dir/final.nnet" 2>/dev/null | awk '/num-params/{print $2}') parameters), ${dur} s at 16 kHz in 10 ms pieces, 1 thread, median of $runs runs:"
  echo "  online: per 10 ms piece p50 $(printf '%s\n' "${p50[@]}" | median) ms, p99 $(printf '%s\n' "${p99[@]}" | median) ms; $(printf '%s\n' "${rtf[@]}" | median)x real time; peak memory $(( $(printf '%s\n' "${mem[@]}" | median) / 1024 )) MB; look-ahead $look ms"
  echo "  offline pipe (compute-lmfb | nnet-forward | bsc-postprocess, whole process): $(printf '%s\n' "${off[@]}" | median)x real time"
  done
done
