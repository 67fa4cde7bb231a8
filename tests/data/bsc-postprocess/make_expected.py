#!/usr/bin/python3
"""Reference outputs of BSC post-processing, computed with scipy.ndimage.

Run once with Debian's python3-scipy (1.10.1):
    /usr/bin/python3 tests/data/bsc-postprocess/make_expected.py tests/data/bsc-postprocess
Writes input_T.txt (T frames x 32 columns of float32 values, one frame a
line) and NAME.txt, the post-processed output for the settings below, with
windows as scipy.ndimage places them and mode="nearest" at the edges.  The
column order is conf/bsc_names_speech32.txt (mouthFunnel is column 5,
mouthPucker column 6).  Read by src/bsc/bsc-postprocess-test.cc.
"""
import os
import sys

import numpy as np
from scipy import ndimage

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(__file__)
rng = np.random.default_rng(4242)
D = 32
FUNNEL, PUCKER = 5, 6


def make_input(T):
    t = np.arange(T)[:, None]
    # Slow articulation-like curves on a per-coefficient floor, noise and a
    # few one-frame spikes the median should remove.
    freq = rng.uniform(0.02, 0.2, size=(1, D))
    phase = rng.uniform(0, 2 * np.pi, size=(1, D))
    floor = rng.uniform(0.0, 0.3, size=(1, D))
    x = floor + 0.25 * (1 + np.sin(2 * np.pi * freq * t + phase))
    x += 0.02 * rng.normal(size=(T, D))
    spikes = rng.random((T, D)) < 0.02
    x[spikes] += 0.5
    return x.astype(np.float32)


def postprocess(x, median=5, bias=60, avg=60, centered=True, gscale=1.5,
                escale=2.5):
    x = x.astype(np.float64)
    m = ndimage.median_filter(x, size=(median, 1), mode="nearest")
    m = m.astype(np.float32).astype(np.float64)
    if bias > 0:
        o1 = 0 if centered else (bias - 1) // 2 if bias % 2 else bias // 2 - 1
        mn = ndimage.minimum_filter1d(m, size=bias, axis=0, mode="nearest",
                                      origin=o1)
        if avg > 0:
            o2 = 0 if centered else (avg - 1) // 2 if avg % 2 else avg // 2 - 1
            b = ndimage.uniform_filter1d(mn, size=avg, axis=0, mode="nearest",
                                         origin=o2)
        else:
            b = np.repeat(mn.mean(axis=0, keepdims=True), x.shape[0], axis=0)
        b = b.astype(np.float32).astype(np.float64)
    else:
        b = np.zeros_like(m)
    s = np.full(D, gscale)
    s[[FUNNEL, PUCKER]] *= escale
    return np.clip((m - b) * s, 0.0, 1.0)


def write(name, a):
    with open(os.path.join(out, name), "w") as f:
        for row in a:
            f.write(" ".join(repr(float(v)) for v in row) + "\n")


x = make_input(150)
write("input_150.txt", x)
write("default.txt", postprocess(x))
write("trailing.txt", postprocess(x, centered=False))
write("min_only.txt", postprocess(x, avg=1))
write("utterance_mean.txt", postprocess(x, avg=0))
write("no_bias.txt", postprocess(x, bias=0))
write("median7_bias31.txt", postprocess(x, median=7, bias=31, avg=31))
xs = make_input(7)
write("input_7.txt", xs)
write("short_default.txt", postprocess(xs))
