#!/usr/bin/env python3
"""Writes the malformed WAV files of the compute-lmfb reliability cases.

  make-bad-wav.py KIND OUT.wav

KIND: truncated (the header promises 16000 16-bit samples, the file holds
4000), nan (32-bit float, a NaN at sample 100), huge (32-bit float, 3e38 at
sample 100), empty (0 samples), ok (4000 16-bit samples).
"""
import math
import struct
import sys


def wav(path, claim, samples, float_fmt=False):
    if float_fmt:
        data = struct.pack('<%df' % len(samples), *samples)
        fmt, bits = 3, 32
    else:
        data = struct.pack('<%dh' % len(samples), *samples)
        fmt, bits = 1, 16
    bps = bits // 8
    dlen = claim * bps
    fmtc = struct.pack('<HHIIHH', fmt, 1, 16000, 16000 * bps, bps, bits)
    riff = 4 + 8 + 16 + 8 + dlen
    with open(path, 'wb') as f:
        f.write(b'RIFF' + struct.pack('<I', riff) + b'WAVE' + b'fmt ' +
                struct.pack('<I', 16) + fmtc + b'data' +
                struct.pack('<I', dlen) + data)


def tone(n):
    return [int(3000 * math.sin(2 * math.pi * 440 * t / 16000)) for t in range(n)]


kind, out = sys.argv[1], sys.argv[2]
if kind == 'truncated':
    wav(out, 16000, tone(4000))
elif kind == 'ok':
    wav(out, 4000, tone(4000))
elif kind in ('nan', 'huge'):
    x = [s / 32768.0 for s in tone(4000)]
    x[100] = float('nan') if kind == 'nan' else 3e38
    wav(out, 4000, x, float_fmt=True)
elif kind == 'empty':
    wav(out, 0, [])
else:
    sys.exit('unknown kind ' + kind)
