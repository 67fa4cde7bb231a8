#!/usr/bin/env python3
"""tests/data/browser/skin_colour.py: helpers of tests/viewer/skin-colour*
(python3's standard library only: zlib and struct decode the PNGs).

  skin_colour.py mean <png> [--threshold=N]
      Prints "<png>: face pixels N of M, mean RGB r g b" (0-255).  A pixel
      is the face's when one of its channels differs by more than N
      (default 24) from the background of its row, the row's leftmost
      pixel (bsc-render's backdrop is a vertical gradient; the viewer's is
      flat; the face touches neither left edge).
  skin_colour.py compare <png-a> <png-b> <tolerance> <ratio-tolerance> [--threshold=N]
      Prints both means, the largest channel difference of the means and the
      largest difference of their G/R and B/R ratios (the hue and saturation
      of the skin, whatever the brightness); exits 1 when the first is over
      <tolerance> (0-255) or the second over <ratio-tolerance>.
  skin_colour.py undo-linear <in.glb> <out.glb>
      Writes a copy of a bsc-export .glb whose COLOR_0 (float VEC3) holds
      the sRGB values again (linear -> sRGB, IEC 61966-2-1): the picture a
      .glb makes when the exporter forgets its sRGB -> linear conversion.
"""
import json
import struct
import sys
import zlib


def read_png(path):
    """Returns (width, height, channels, bytes) of an 8-bit RGB/RGBA PNG."""
    data = open(path, 'rb').read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise SystemExit(path + ': not a PNG')
    pos, idat, hdr = 8, [], None
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            hdr = struct.unpack('>IIBBBBB', body)
        elif kind == b'IDAT':
            idat.append(body)
        elif kind == b'IEND':
            break
    w, h, depth, ctype, _, _, interlace = hdr
    if depth != 8 or ctype not in (2, 6) or interlace != 0:
        raise SystemExit('%s: only 8-bit RGB/RGBA non-interlaced PNGs (depth %d, colour type %d, interlace %d)'
                         % (path, depth, ctype, interlace))
    ch = 3 if ctype == 2 else 4
    raw = zlib.decompress(b''.join(idat))
    stride = w * ch
    out = bytearray(h * stride)
    prev = bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(ch, stride):
                line[i] = (line[i] + line[i - ch]) & 255
        elif f == 2:
            for i in range(stride):
                line[i] = (line[i] + prev[i]) & 255
        elif f == 3:
            for i in range(stride):
                left = line[i - ch] if i >= ch else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                a = line[i - ch] if i >= ch else 0
                b = prev[i]
                c = prev[i - ch] if i >= ch else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        elif f != 0:
            raise SystemExit('%s: bad filter %d' % (path, f))
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return w, h, ch, out


def mean_face(path, threshold):
    w, h, ch, px = read_png(path)
    s = [0, 0, 0]
    n = 0
    for y in range(h):
        row = y * w * ch
        bg = px[row:row + 3]
        for x in range(w):
            i = row + x * ch
            r, g, b = px[i], px[i + 1], px[i + 2]
            if abs(r - bg[0]) > threshold or abs(g - bg[1]) > threshold or abs(b - bg[2]) > threshold:
                s[0] += r
                s[1] += g
                s[2] += b
                n += 1
    if n == 0:
        raise SystemExit(path + ': no pixel differs from the background')
    return n, w * h, [v / n for v in s]


def line(path, m):
    return '%s: face pixels %d of %d, mean RGB %.1f %.1f %.1f' % (path, m[0], m[1], m[2][0], m[2][1], m[2][2])


def undo_linear(src, dst):
    b = bytearray(open(src, 'rb').read())
    n = struct.unpack('<I', b[12:16])[0]
    j = json.loads(bytes(b[20:20 + n]))
    acc = j['accessors'][j['meshes'][0]['primitives'][0]['attributes']['COLOR_0']]
    if acc['componentType'] != 5126 or acc['type'] != 'VEC3':
        raise SystemExit(src + ': COLOR_0 is not float VEC3')
    view = j['bufferViews'][acc['bufferView']]
    bin_start = 20 + n + 8  # the BIN chunk's header
    start = bin_start + view.get('byteOffset', 0) + acc.get('byteOffset', 0)
    step = view.get('byteStride', 12)
    for v in range(acc['count']):
        for c in range(3):
            o = start + v * step + 4 * c
            x = struct.unpack('<f', b[o:o + 4])[0]
            x = min(1.0, max(0.0, x))
            y = 12.92 * x if x <= 0.0031308 else 1.055 * x ** (1 / 2.4) - 0.055
            b[o:o + 4] = struct.pack('<f', y)
    open(dst, 'wb').write(b)


def main(argv):
    threshold = 24
    args = []
    for a in argv:
        if a.startswith('--threshold='):
            threshold = float(a.split('=', 1)[1])
        else:
            args.append(a)
    if len(args) == 2 and args[0] == 'mean':
        print(line(args[1], mean_face(args[1], threshold)))
        return 0
    if len(args) == 5 and args[0] == 'compare':
        a, b = mean_face(args[1], threshold), mean_face(args[2], threshold)
        tol, rtol = float(args[3]), float(args[4])
        print(line(args[1], a))
        print(line(args[2], b))
        d = max(abs(a[2][c] - b[2][c]) for c in range(3))
        ra = [a[2][c] / a[2][0] for c in (1, 2)]
        rb = [b[2][c] / b[2][0] for c in (1, 2)]
        dr = max(abs(ra[k] - rb[k]) for k in range(2))
        print('G/R B/R %.3f %.3f and %.3f %.3f' % (ra[0], ra[1], rb[0], rb[1]))
        print('largest channel difference %.1f (tolerance %g): %s' % (d, tol, 'within' if d <= tol else 'OVER'))
        print('largest ratio difference %.3f (tolerance %g): %s' % (dr, rtol, 'within' if dr <= rtol else 'OVER'))
        ok = d <= tol and dr <= rtol
        print('same colour' if ok else 'DIFFERENT colours')
        return 0 if ok else 1
    if len(args) == 3 and args[0] == 'undo-linear':
        undo_linear(args[1], args[2])
        return 0
    sys.stderr.write(__doc__)
    return 2


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
