#!/usr/bin/env python3
# Writes the tiny BSC targets of the nnet-regress golden tests (seeded, so the
# files are reproducible), for the utterances of ../nnet (feats.ark and
# feats_cv.ark, whose frames belong to one of 3 classes given by ali*.ark):
# 6 columns named in bsc_names6.txt; 5 follow a per-class "viseme" target
# smoothed over time (coarticulation) plus noise, so the acoustic model's
# bottleneck predicts them; one (eyeBlinkLeft) is random blinks that no audio
# model can predict.  Also bad-input copies of the held-out targets.
import random

NAMES = ["jawOpen", "mouthClose", "eyeBlinkLeft", "mouthFunnel",
         "mouthPucker", "mouthSmileLeft"]
# Viseme targets per class for the columns other than the blink.
VISEME = [[0.70, 0.05, None, 0.10, 0.05, 0.30],
          [0.10, 0.80, None, 0.05, 0.10, 0.05],
          [0.30, 0.10, None, 0.60, 0.70, 0.10]]

def read_ali(path):
    out = []
    for line in open(path):
        toks = line.split()
        out.append((toks[0], [int(t) for t in toks[1:]]))
    return out

def targets(rng, ali):
    rows, state, blink = [], None, 0
    for c in ali:
        goal = VISEME[c]
        if state is None:
            state = [g if g is not None else 0.0 for g in goal]
        state = [s if g is None else s + 0.5 * (g - s) for s, g in zip(state, goal)]
        if blink == 0 and rng.random() < 0.08:
            blink = 3
        b = 0.9 if blink > 0 else 0.0
        blink = max(0, blink - 1)
        row = [s + rng.gauss(0, 0.02) for s in state]
        row[2] = b
        rows.append([min(1.0, max(0.0, x)) for x in row])
    return rows

def write(path, utts):
    with open(path, "w") as f:
        for key, rows in utts:
            f.write(key + "  [\n")
            for i, row in enumerate(rows):
                f.write("  " + " ".join("%.4f" % x for x in row))
                f.write(" ]\n" if i == len(rows) - 1 else " \n")

rng = random.Random(60)
train = [(k, targets(rng, a)) for k, a in read_ali("../nnet/ali.ark")]
cv = [(k, targets(rng, a)) for k, a in read_ali("../nnet/ali_cv.ark")]
write("bsc.ark", train)
write("bsc_cv.ark", cv)
with open("bsc_names6.txt", "w") as f:
    f.write("".join(n + "\n" for n in NAMES))
with open("bsc_speech4.txt", "w") as f:
    f.write("# the columns an audio model can predict\n")
    f.write("".join(n + "\n" for n in ["jawOpen", "mouthClose", "mouthFunnel",
                                      "mouthPucker"]))
# Lengths: spk2-utt01 5 frames short (beyond --length-tolerance=2),
# spk2-utt02 one frame short (within it: trimmed).
write("bsc_cv_short.ark", [(k, r[:-5] if k == "spk2-utt01" else
                            r[:-1] if k == "spk2-utt02" else r) for k, r in cv])
# A NaN in frame 3 of spk2-utt00.
nan = [(k, [list(x) for x in r]) for k, r in cv]
nan[0][1][3][1] = float("nan")
write("bsc_cv_nan.ark", nan)
# Targets under other keys: every utterance lacks targets.
write("bsc_cv_otherkeys.ark", [("spk9-" + k, r) for k, r in cv])
