#!/usr/bin/env bash
# Benchmark: training speed of lattice-free sMBR (nnet-train-smbr) against
# frame cross-entropy (nnet-train-frame) on the same network and data, one
# epoch each, one thread, and the share of sMBR time spent in the
# denominator graph (forward-backward) rather than the network.
# Network: the paper's acoustic model (40 bins x 21 frames, conv 128 x 21x8,
# 5 x 1024 SELU, 512 bottleneck) over the 122 monophone pdfs of
# tests/data/gmm/1.mdl; the phone n-gram (order BENCH_LM_ORDER, default 3)
# is estimated from random phone sequences over its 40 phones, so nearly
# every history is seen (a large graph).  Utterances of 300 frames (3 s).
#   tests/bench/smbr-bench.sh [frames] [runs]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
frames=${1:-6000}
runs=${2:-3}
order=${BENCH_LM_ORDER:-3}
work=${BENCH_WORK:-$root/tests/bench/work}/smbr
mkdir -p "$work"
bin="$root/bin"
PY=/usr/bin/python3
mdl="$root/tests/data/gmm/1.mdl"
median() { sort -n | awk '{a[NR]=$1} END{print a[int((NR+1)/2)]}'; }

# Random features; per utterance SIL, random phones of 3..12 frames, SIL,
# with pdf targets following the monophone numbering (SIL 0..4, phone p's
# states 5 + 3 (p - 2) + s) and the phone sequences for the n-gram.
feats="$work/feats_$frames.ark" pdf="$work/pdf_$frames.ark" phones="$work/phones_$frames.ark"
if [ ! -f "$feats" ] || [ ! -f "$pdf" ] || [ ! -f "$phones" ]; then
  $PY - "$feats" "$pdf" "$phones" "$frames" <<'PY'
import random, struct, sys
feats, pdf, phones, frames = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
rng = random.Random(0)
with open(feats, 'wb') as f, open(pdf, 'w') as a, open(phones, 'w') as p:
    u = 0
    while frames > 0:
        n = min(300, frames); frames -= n
        seq, tgt = [1], [rng.randrange(5) for _ in range(20)]
        while len(tgt) < n - 20:
            ph = rng.randrange(2, 41); d = rng.randint(3, 12)
            seq.append(ph)
            tgt += [5 + 3 * (ph - 2) + min(2, 3 * i // d) for i in range(d)]
        tgt = (tgt + [0] * n)[:n]; seq.append(1)
        data = struct.pack('<%df' % (n * 40), *[rng.gauss(0, 1) for _ in range(n * 40)])
        f.write(b'utt%04d \0BFM \x04' % u + struct.pack('<i', n) + b'\x04' + struct.pack('<i', 40) + data)
        a.write('utt%04d %s\n' % (u, ' '.join(map(str, tgt))))
        p.write('utt%04d %s\n' % (u, ' '.join(map(str, seq))))
        u += 1
PY
fi
# The paper's network over 122 outputs.
"$root/utils/make_am_proto.sh" 122 > "$work/am.proto"
"$bin/nnet-init" --print-args=false --seed=1 "--norm-feats=ark:$feats" "$work/am.proto" "$work/am.nnet" 2>/dev/null

echo "smbr-bench: $frames frames (300 per utterance), 122 pdfs, phone $order-gram, one thread, median of $runs runs"
: > "$work/xent.fps"; : > "$work/smbr.fps"; : > "$work/graph.pct"
for _ in $(seq "$runs"); do
  "$bin/nnet-train-frame" --num-threads=1 --max-iters=1 --minibatch-size=256 \
    "$work/am.nnet" "ark:$feats" "ark:$pdf" "$work/xent.nnet" 2> "$work/xent.log"
  sed -n 's/.*Epoch 1: training loss .* (\([0-9]*\) frames\/s).*/\1/p' "$work/xent.log" >> "$work/xent.fps"
  "$bin/nnet-train-smbr" --num-threads=1 --num-iters=1 --lm-order="$order" \
    "$mdl" "ark:$phones" "$work/am.nnet" "ark:$feats" "ark:$pdf" "$work/smbr.nnet" 2> "$work/smbr.log"
  sed -n 's/.*Epoch 1 training: .* (\([0-9]*\) frames\/s, \([0-9.e+-]*\)% in the graph).*/\1 \2/p' \
    "$work/smbr.log" > "$work/last"
  cut -d' ' -f1 "$work/last" >> "$work/smbr.fps"
  cut -d' ' -f2 "$work/last" >> "$work/graph.pct"
done
graph=$(sed -n 's/.*Denominator graph: \(.*\)/\1/p' "$work/smbr.log")
xent=$(median < "$work/xent.fps"); smbr=$(median < "$work/smbr.fps"); pct=$(median < "$work/graph.pct")
echo "  denominator graph: $graph"
echo "  cross-entropy training (minibatch 256): $xent frames/s"
echo "  sMBR training (one step per utterance): $smbr frames/s ($(awk -v a="$smbr" -v b="$xent" 'BEGIN { printf "%.2f", a / b }')x cross-entropy)"
echo "  sMBR time in the denominator graph: $pct% (the network and the rest: $(awk -v p="$pct" 'BEGIN { printf "%.1f", 100 - p }')%)"
