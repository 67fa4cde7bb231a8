#!/usr/bin/env python3
# Writes the tiny synthetic data of the nnet golden tests (seeded, so the
# files are reproducible): 8-dim "filterbank" features whose frames belong
# to one of 3 classes (a bump at a class-specific band plus noise), with
# per-frame class ids as alignments; a prior-count vector; bad-input copies.
import random

def utt(rng, n):
    feats, ali = [], []
    while len(ali) < n:
        c = rng.randrange(3)
        for _ in range(rng.randint(3, 8)):
            ali.append(c)
    ali = ali[:n]
    for c in ali:
        row = [5.0 + rng.gauss(0, 1.0) for _ in range(8)]
        for b in range(3 * c, 3 * c + 3):
            if b < 8:
                row[b] += 1.2
        feats.append(row)
    return feats, ali

def write(prefix, nutts, seed, nframes):
    rng = random.Random(seed)
    with open(prefix + "feats%s.ark" % nutts[1], "w") as f, \
         open(prefix + "ali%s.ark" % nutts[1], "w") as a:
        for u in range(nutts[0]):
            feats, ali = utt(rng, nframes + u)
            key = "%s%02d" % (nutts[2], u)
            f.write(key + "  [\n")
            for i, row in enumerate(feats):
                f.write("  " + " ".join("%.4f" % x for x in row))
                f.write(" ]\n" if i == len(feats) - 1 else " \n")
            a.write(key + " " + " ".join(str(x) for x in ali) + " \n")

write("", (8, "", "spk1-utt"), 1, 40)
write("", (3, "_cv", "spk2-utt"), 2, 30)
with open("prior.vec", "w") as f:
    f.write(" [ 120 100 90 ]\n")
# Bad inputs: one utterance with 7-dim features, one with a NaN.
lines = open("feats_cv.ark").read().split("\n")
out, key_no = [], -1
for line in lines:
    if line.endswith("["):
        key_no += 1
    if key_no == 1 and line.startswith("  "):
        line = " ".join(line.split()[:7] + (["]"] if line.endswith("]") else []))
        line = "  " + line
    out.append(line)
open("feats_baddim.ark", "w").write("\n".join(out))
lines = open("feats_cv.ark").read().split("\n")
toks = lines[2].split()
toks[4] = "nan"
lines[2] = "  " + " ".join(toks) + " "
open("feats_nan.ark", "w").write("\n".join(lines))
