#!/usr/bin/env python3
"""Reference for transform-feats tests: y = x T^T (+ b) in double precision,
from Kaldi's binary filterbank archive and the text transforms in
../kaldi/inputs.  Written by hand in plain Python (no lipkit code), output
as a Kaldi text archive.  Run from tests/data/feat:
  python3 make_transform_ref.py ../kaldi/fbank40_hamming_10ms.ark \
      ../kaldi/inputs/affine_40x41.txt espeak_04 short_0.1s > fbank40_affine.txt
"""
import struct
import sys


def read_ark(path):
    data = open(path, 'rb').read()
    pos, out = 0, []
    while pos < len(data):
        sp = data.index(b' ', pos)
        key = data[pos:sp].decode()
        pos = sp + 1
        assert data[pos:pos + 2] == b'\0B' and data[pos + 2:pos + 5] == b'FM '
        rows, cols = struct.unpack('<xixi', data[pos + 5:pos + 15])
        pos += 15
        vals = struct.unpack('<%df' % (rows * cols), data[pos:pos + 4 * rows * cols])
        pos += 4 * rows * cols
        out.append((key, [vals[r * cols:(r + 1) * cols] for r in range(rows)]))
    return out


def read_text_matrix(path):
    tok = open(path).read().replace('[', ' ').replace(']', ' ').split('\n')
    return [[float(v) for v in line.split()] for line in tok if line.split()]


def main():
    feats, trans = read_ark(sys.argv[1]), read_text_matrix(sys.argv[2])
    keep = set(sys.argv[3:])
    for key, rows in feats:
        if keep and key not in keep:
            continue
        print(key + '  [')
        for r, x in enumerate(rows):
            dim = len(x)
            y = []
            for t in trans:
                s = sum(t[j] * x[j] for j in range(dim))
                if len(t) == dim + 1:
                    s += t[dim]
                y.append(s)
            print('  ' + ' '.join('%.9g' % v for v in y) + (' ]' if r == len(rows) - 1 else ''))


main()
