#!/usr/bin/env python3
"""Writes the tiny lang directory and integer transcripts of the GMM tests.

Usage: make_lang.py <text> <cmudict> <outdir>
Phones: SIL (id 1, the optional silence) and the 39 ARPAbet phones without
stress marks; words: every word of <text> with all of its CMUdict
pronunciations.  Formats are Kaldi's (phones.txt, words.txt, topo as
utils/gen_topo.pl writes it, phones/align_lexicon.int, phones/sets.int,
phones/optional_silence.int, oov.int).
"""
import os
import re
import sys

text_path, dict_path, out = sys.argv[1:4]
utts = [l.split() for l in open(text_path) if l.strip()]
words = sorted({w for u in utts for w in u[1:]})
prons = {}
for line in open(dict_path, encoding="utf-8"):
    f = line.split()
    if not f:
        continue
    w = re.sub(r"\(\d+\)$", "", f[0])
    if w in words:
        p = [re.sub(r"\d", "", x) for x in f[1:]]
        prons.setdefault(w, [])
        if p not in prons[w]:
            prons[w].append(p)
missing = [w for w in words if w not in prons]
if missing:
    sys.exit("no pronunciation for: " + " ".join(missing))
arpabet = ("AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG "
           "OW OY P R S SH T TH UH UW V W Y Z ZH").split()
phones = ["SIL"] + arpabet
pid = {p: i + 1 for i, p in enumerate(phones)}
wid = {w: i + 1 for i, w in enumerate(["<unk>"] + words)}
os.makedirs(os.path.join(out, "phones"), exist_ok=True)
with open(os.path.join(out, "phones.txt"), "w") as f:
    f.write("<eps> 0\n")
    for p in phones:
        f.write("%s %d\n" % (p, pid[p]))
with open(os.path.join(out, "words.txt"), "w") as f:
    f.write("<eps> 0\n")
    for w, i in sorted(wid.items(), key=lambda x: x[1]):
        f.write("%s %d\n" % (w, i))
    f.write("#0 %d\n" % (len(wid) + 1))
with open(os.path.join(out, "oov.int"), "w") as f:
    f.write("%d\n" % wid["<unk>"])
with open(os.path.join(out, "phones", "optional_silence.int"), "w") as f:
    f.write("%d\n" % pid["SIL"])
with open(os.path.join(out, "phones", "sets.int"), "w") as f:
    for p in phones:
        f.write("%d\n" % pid[p])
with open(os.path.join(out, "phones", "align_lexicon.int"), "w") as f:
    f.write("0 0 %d\n" % pid["SIL"])
    for w in words:
        for p in prons[w]:
            f.write("%d %d %s\n" % (wid[w], wid[w], " ".join(str(pid[x]) for x in p)))
nonsil = " ".join(str(pid[p]) for p in arpabet)
with open(os.path.join(out, "topo"), "w") as f:
    f.write("<Topology>\n<TopologyEntry>\n<ForPhones>\n%s\n</ForPhones>\n" % nonsil)
    for s in range(3):
        f.write("<State> %d <PdfClass> %d <Transition> %d 0.75 <Transition> %d 0.25 </State>\n"
                % (s, s, s, s + 1))
    f.write("<State> 3 </State>\n</TopologyEntry>\n")
    f.write("<TopologyEntry>\n<ForPhones>\n%d\n</ForPhones>\n" % pid["SIL"])
    f.write("<State> 0 <PdfClass> 0 " + "".join(
        "<Transition> %d 0.25 " % d for d in range(4)) + "</State>\n")
    for s in range(1, 4):
        f.write("<State> %d <PdfClass> %d " % (s, s) + "".join(
            "<Transition> %d 0.25 " % d for d in range(1, 5)) + "</State>\n")
    f.write("<State> 4 <PdfClass> 4 <Transition> 4 0.75 <Transition> 5 0.25 </State>\n")
    f.write("<State> 5 </State>\n</TopologyEntry>\n</Topology>\n")
with open(os.path.join(out, "..", "text.int"), "w") as f:
    for u in utts:
        f.write(u[0] + " " + " ".join(str(wid[w]) for w in u[1:]) + "\n")
