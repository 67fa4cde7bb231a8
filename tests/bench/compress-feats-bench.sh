#!/usr/bin/env bash
# Benchmark: Kaldi compressed matrices through copy-feats, on a generated
# archive of 1000 x 40 float matrices: compression (--compress=true,
# method 1 = CM for these), and decompression (CM archive to a plain float
# archive on /dev/null).  Prints the median wall and user CPU time of
# [runs] runs and the throughput in MB of float input per second of CPU.
#   tests/bench/compress-feats-bench.sh [size_mb] [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
size_mb=${1:-100}
runs=${2:-3}
work=${BENCH_WORK:-$root/tests/bench/work}
mkdir -p "$work"
ark="$work/compress_${size_mb}mb.ark"
if [ ! -f "$ark" ]; then
  python3 - "$ark" "$size_mb" <<'PY'
import random, struct, sys
path, size_mb = sys.argv[1], int(sys.argv[2])
rows, cols = 1000, 40
random.seed(1)
header = b'\0BFM ' + b'\x04' + struct.pack('<i', rows) + b'\x04' + struct.pack('<i', cols)
n = max(1, size_mb * 1000000 // (rows * cols * 4 + 30))
with open(path, 'wb') as f:
    for i in range(n):
        # a new matrix every 10 utterances keeps generation fast but the
        # column statistics varied
        if i % 10 == 0:
            payload = struct.pack('<%df' % (rows * cols),
                                  *[random.gauss(i % 7, 5) for _ in range(rows * cols)])
        f.write(b'utt%06d ' % i + header + payload)
PY
fi
mb=$(python3 -c "import os; print(os.path.getsize('$ark')/1e6)")
median() {  # median "wall user" of $runs runs of "$@"
  for _ in $(seq "$runs"); do
    /usr/bin/time -f "%e %U" -o "$work/time.txt" "$@" >/dev/null 2>"$work/stderr.txt" \
      || { cat "$work/stderr.txt" >&2; exit 1; }
    cat "$work/time.txt"
  done | sort -k2 -n | awk -v n="$runs" 'NR==int((n+1)/2){print}'
}
read -r w_c u_c < <(median "$root/bin/copy-feats" --print-args=false --compress=true \
  "ark:$ark" "ark:$work/compressed.ark")
read -r w_d u_d < <(median "$root/bin/copy-feats" --print-args=false \
  "ark:$work/compressed.ark" "ark:/dev/null")
cmb=$(python3 -c "import os; print(os.path.getsize('$work/compressed.ark')/1e6)")
python3 - "$mb" "$cmb" "$w_c" "$u_c" "$w_d" "$u_d" <<'PY'
import sys
mb, cmb, wc, uc, wd, ud = map(float, sys.argv[1:])
print(f"compress-feats-bench: input {mb:.0f} MB float, compressed {cmb:.0f} MB (CM)")
print(f"compress-feats-bench: compress   wall {wc:6.2f} s  user {uc:6.2f} s  {mb/max(uc,1e-3):7.0f} MB/s of CPU")
print(f"compress-feats-bench: decompress wall {wd:6.2f} s  user {ud:6.2f} s  {mb/max(ud,1e-3):7.0f} MB/s of CPU")
PY
rm -f "$work/compressed.ark"
