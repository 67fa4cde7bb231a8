#!/usr/bin/env bash
# Benchmark: bsc-postprocess throughput with the paper's defaults, whole-
# utterance and streaming (--online), on a generated archive of 32-column
# BSCs (default 60 minutes at 60 fps in 1-minute utterances).  Prints
# frames/s and real-time factor (median of runs, /usr/bin/time wall clock,
# binary archive in and out, one process on one core).
#   tests/bench/bsc-postprocess-bench.sh [minutes] [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
minutes=${1:-60}
runs=${2:-3}
work=${BENCH_WORK:-$root/tests/bench/work}
mkdir -p "$work"
ark="$work/bsc32_${minutes}min.ark"
if [ ! -f "$ark" ]; then
  echo "bsc-postprocess-bench: generating $ark" >&2
  python3 - "$ark" "$minutes" <<'PY'
import math, random, struct, sys
path, minutes = sys.argv[1], int(sys.argv[2])
rows, cols = 3600, 32                      # one minute at 60 fps
random.seed(0)
vals = [0.3 + 0.3 * math.sin(0.05 * t + c) + random.gauss(0, 0.05)
        for t in range(rows) for c in range(cols)]
payload = struct.pack('<%df' % (rows * cols), *vals)
header = b'\0BFM ' + b'\x04' + struct.pack('<i', rows) + b'\x04' + struct.pack('<i', cols)
with open(path, 'wb') as f:
    for i in range(minutes):
        f.write(b'utt%04d ' % i + header + payload)
PY
fi
frames=$((minutes * 3600))
timeit() {  # prints the median "wall peak-kB" of $runs runs of "$@"
  local t=()
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null 2>"$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
    t+=("$(cat "$work/time.txt")")
  done
  printf '%s\n' "${t[@]}" | sort -n | awk -v n="$runs" 'NR==int((n+1)/2){print}'
}
pp=("$root/bin/bsc-postprocess" --print-args=false --names="$root/conf/bsc_names_speech32.txt")
read -r t_off m_off < <(timeit "${pp[@]}" "ark:$ark" "ark:$work/pp_off.ark")
read -r t_on m_on < <(timeit "${pp[@]}" --online "ark:$ark" "ark:$work/pp_on.ark")
cmp "$work/pp_off.ark" "$work/pp_on.ark" || { echo "streaming output differs" >&2; exit 1; }
for x in "offline $t_off $m_off" "online $t_on $m_on"; do
  set -- $x
  python3 -c "import sys; n,t,m=$frames,max($2,1e-3),$3; print(f'bsc-postprocess-bench: {\"$1\":8s} {t:6.2f} s  {n/t:10.0f} frames/s  {n/60/t:8.0f}x real time  peak RSS {m/1024:.1f} MB')"
done
rm -f "$work/pp_off.ark" "$work/pp_on.ark"
