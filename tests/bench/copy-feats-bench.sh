#!/usr/bin/env bash
# Benchmark: copy-feats throughput, binary archive to binary archive, on a
# generated archive of about 500 MB, against cat of the same file (the
# limit).  Prints MB/s for each and the ratio.  Uses /usr/bin/time.
#   tests/bench/copy-feats-bench.sh [size_mb] [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
size_mb=${1:-500}
runs=${2:-3}
work=${BENCH_WORK:-$root/tests/bench/work}
mkdir -p "$work"
ark="$work/random_${size_mb}mb.ark"
if [ ! -f "$ark" ]; then
  echo "copy-feats-bench: generating $ark" >&2
  python3 - "$ark" "$size_mb" <<'PY'
import random, struct, sys
path, size_mb = sys.argv[1], int(sys.argv[2])
rows, cols = 1000, 40                      # 10 s of 40-dim features per matrix
random.seed(0)
payload = struct.pack('<%df' % (rows * cols), *[random.gauss(0, 5) for _ in range(rows * cols)])
header = b'\0BFM ' + b'\x04' + struct.pack('<i', rows) + b'\x04' + struct.pack('<i', cols)
n = size_mb * 1000000 // (len(payload) + 30)
with open(path, 'wb') as f:
    for i in range(n):
        f.write(b'utt%06d ' % i + header + payload)
PY
fi
bytes=$(stat -c %s "$ark")
mb=$(python3 -c "print($bytes/1e6)")
timeit() {  # prints the median wall time of $runs runs of "$@"
  local t=()
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null 2>"$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
    t+=("$(cat "$work/time.txt")")
  done
  printf '%s\n' "${t[@]}" | sort -n | awk -v n="$runs" 'NR==int((n+1)/2){print}'
}
cat "$ark" > /dev/null   # warm the page cache
read -r t_cat m_cat < <(timeit sh -c "cat '$ark' > '$work/out_cat.ark'")
read -r t_cf m_cf < <(timeit "$root/bin/copy-feats" --print-args=false "ark:$ark" "ark:$work/out_cf.ark")
cmp "$ark" "$work/out_cf.ark" || { echo "copy-feats output differs from input" >&2; exit 1; }
python3 - "$mb" "$t_cat" "$t_cf" "$m_cf" <<'PY'
import sys
mb, tc, tf, mem = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
print(f"copy-feats-bench: archive {mb:.0f} MB")
print(f"copy-feats-bench: cat        {tc:6.2f} s  {mb/max(tc,1e-3):8.0f} MB/s")
print(f"copy-feats-bench: copy-feats {tf:6.2f} s  {mb/max(tf,1e-3):8.0f} MB/s  peak RSS {mem/1024:.1f} MB")
print(f"copy-feats-bench: copy-feats / cat time ratio {tf/max(tc,1e-3):.2f} (target <= 2)")
PY
rm -f "$work/out_cat.ark" "$work/out_cf.ark"
