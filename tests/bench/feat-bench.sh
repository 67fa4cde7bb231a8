#!/usr/bin/env bash
# Benchmark: whole-process time and peak memory of compute-lmfb (40 bins,
# Hamming, 25/10 ms, dither 0) and compute-mfcc (Kaldi defaults, dither 0)
# on a 10-minute 16 kHz file made by concatenating the test wavs with sox,
# one thread; and the peak memory on a 60-minute file (it must not grow).
# Prints the median over the runs of the wall time, the CPU time (user +
# sys) and the peak resident memory (/usr/bin/time -v), and the real-time
# factor (audio seconds / wall seconds).  If Kaldi's compute-fbank-feats is
# on PATH it is run the same way for comparison.
#   tests/bench/feat-bench.sh [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
runs=${1:-5}
work=${BENCH_WORK:-$root/tests/bench/work}
mkdir -p "$work"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
wav=$root/tests/data/wav
once=$work/feat_once.wav
if [ ! -f "$work/feat_10min.wav" ]; then
  sox "$wav"/espeak_0[1-4].wav "$wav"/lv_08[789]0.wav "$once"
  reps=$(awk -v d="$(soxi -D "$once")" 'BEGIN { print int(3600 / d) + 1 }')
  files=(); for ((i = 0; i < reps; i++)); do files+=("$once"); done
  sox "${files[@]}" "$work/feat_60min.wav" trim 0 3600
  sox "$work/feat_60min.wav" "$work/feat_10min.wav" trim 0 600
fi
for m in 10 60; do echo "long $work/feat_${m}min.wav" > "$work/feat_${m}min.scp"; done

# measure NAME AUDIO_SECONDS CMD...: median wall, cpu, peak RSS of runs
measure() {
  local name=$1 secs=$2; shift 2
  local walls=() cpus=() rss=()
  for ((r = 0; r < runs; r++)); do
    /usr/bin/time -v "$@" 2> "$work/time.txt" > /dev/null
    walls+=("$(awk -F': ' '/Elapsed/ { n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s }' "$work/time.txt")")
    cpus+=("$(awk -F': ' '/User time/ { u = $2 } /System time/ { s = $2 } END { print u + s }' "$work/time.txt")")
    rss+=("$(awk -F': ' '/Maximum resident/ { print $2 }' "$work/time.txt")")
  done
  local mw mc mr
  mw=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  mc=$(printf '%s\n' "${cpus[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  mr=$(printf '%s\n' "${rss[@]}" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }')
  awk -v n="$name" -v w="$mw" -v c="$mc" -v r="$mr" -v s="$secs" -v k="$runs" 'BEGIN {
    printf "%-34s wall %6.3f s (%6.0fx real time)  cpu %6.3f s (%6.0fx)  peak %6.1f MB  [median of %d]\n",
      n, w, s / w, c, (c > 0 ? s / c : 0), r / 1024, k }'
}
F40="--num-mel-bins=40 --window-type=hamming --frame-length=25 --frame-shift=10 --dither=0"
echo "feat-bench: $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
measure "compute-lmfb 10 min (40 hamming)" 600 "$root/bin/compute-lmfb" $F40 "scp:$work/feat_10min.scp" ark:/dev/null
measure "compute-mfcc 10 min (defaults)" 600 "$root/bin/compute-mfcc" --dither=0 "scp:$work/feat_10min.scp" ark:/dev/null
measure "compute-lmfb 60 min (40 hamming)" 3600 "$root/bin/compute-lmfb" $F40 "scp:$work/feat_60min.scp" ark:/dev/null
if command -v compute-fbank-feats > /dev/null; then
  measure "Kaldi compute-fbank-feats 10 min" 600 compute-fbank-feats $F40 "scp:$work/feat_10min.scp" ark:/dev/null
fi
