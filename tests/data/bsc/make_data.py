#!/usr/bin/python3
"""Small synthetic BSC archives and a Live Link Face take for the bsc-* tests.

Run once (Debian's python3 with python3-numpy):
    /usr/bin/python3 tests/data/bsc/make_data.py tests/data/bsc
Writes Kaldi text archives of float matrices (one row per 60 fps frame):
  ref51.txt     utt1 (120 frames), utt2 (90 frames): 51 columns in the order
                of conf/bsc_names_51.txt, values in [0, 1]
  pred32.txt    utt1, utt2 and utt3 (not in ref51): 32 columns in the order of
                conf/bsc_names_speech32.txt: the reference's speech shapes,
                noisy, on a floor of 0.1 (the bias post-processing removes)
and take30.csv, a Live Link Face CSV of 45 frames at 30 fps (timecodes from
10:20:30:00.000) whose 52 shapes follow slow sine curves.
"""
import os
import sys

import numpy as np

out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(__file__)
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
rng = np.random.default_rng(60)


def names(path):
    with open(os.path.join(root, path)) as f:
        return [l.split("#")[0].strip() for l in f if l.split("#")[0].strip()]


n51 = names("conf/bsc_names_51.txt")
n32 = names("conf/bsc_names_speech32.txt")
sel = [n51.index(n) for n in n32]


def curves(T, D):
    t = np.arange(T)[:, None]
    f = rng.uniform(0.01, 0.08, size=(1, D))
    p = rng.uniform(0, 2 * np.pi, size=(1, D))
    a = rng.uniform(0.1, 0.5, size=(1, D))
    return np.clip(a * (1 + np.sin(2 * np.pi * f * t + p)) / 2
                   + 0.02 * rng.normal(size=(T, D)), 0, 1).astype(np.float32)


def write_ark(path, mats):
    with open(path, "w") as f:
        for key, m in mats:
            f.write("%s  [\n" % key)
            for i, row in enumerate(m):
                f.write("  " + " ".join("%.4f" % v for v in row)
                        + (" ]\n" if i == len(m) - 1 else " \n"))


ref = [("utt1", curves(120, 51)), ("utt2", curves(90, 51))]
pred = []
for key, m in ref:
    p = m[:, sel] + 0.1 + 0.03 * rng.normal(size=(len(m), 32))
    pred.append((key, np.clip(p, 0, 1).astype(np.float32)))
pred.append(("utt3", curves(30, 32)))
write_ark(os.path.join(out, "ref51.txt"), ref)
write_ark(os.path.join(out, "pred32.txt"), pred)

llf = ["EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft",
       "EyeLookUpLeft", "EyeSquintLeft", "EyeWideLeft", "EyeBlinkRight",
       "EyeLookDownRight", "EyeLookInRight", "EyeLookOutRight",
       "EyeLookUpRight", "EyeSquintRight", "EyeWideRight", "JawForward",
       "JawRight", "JawLeft", "JawOpen", "MouthClose", "MouthFunnel",
       "MouthPucker", "MouthRight", "MouthLeft", "MouthSmileLeft",
       "MouthSmileRight", "MouthFrownLeft", "MouthFrownRight",
       "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft",
       "MouthStretchRight", "MouthRollLower", "MouthRollUpper",
       "MouthShrugLower", "MouthShrugUpper", "MouthPressLeft",
       "MouthPressRight", "MouthLowerDownLeft", "MouthLowerDownRight",
       "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft",
       "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft", "BrowOuterUpRight",
       "CheekPuff", "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft",
       "NoseSneerRight", "TongueOut", "HeadYaw", "HeadPitch", "HeadRoll",
       "LeftEyeYaw", "LeftEyePitch", "LeftEyeRoll", "RightEyeYaw",
       "RightEyePitch", "RightEyeRoll"]
take = curves(45, 52)
with open(os.path.join(out, "take30.csv"), "w") as f:
    f.write("Timecode,BlendShapeCount," + ",".join(llf) + "\n")
    for i, row in enumerate(take):
        s = 30 + i // 30
        f.write("10:20:%02d:%02d.000,61," % (s, i % 30)
                + ",".join("%.5f" % v for v in row)
                + ",0.1,-0.2,0.05,0,0,0,0,0,0\n")

# small32.txt: two short utterances (5 and 3 frames) of 32 speech shapes,
# for the export tests.
small = [("a1", np.round(curves(5, 32), 4)), ("a2", np.round(curves(3, 32), 4))]
write_ark(os.path.join(out, "small32.txt"), small)
