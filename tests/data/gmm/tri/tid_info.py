#!/usr/bin/env python3
"""Per-frame (phone, hmm-state, transition index, pdf) of alignments, from a
text-format model (gmm-mixup --binary=false writes one) and a text archive.

  tid_info.py <model-text> <alignments-text-archive>
prints "<utt> phone:state:index:pdf ..." per utterance.
"""
import sys

text = open(sys.argv[1]).read()
topo = text[text.index("<Topology>"):text.index("</Topology>")]
ntrans = {}
for block in topo.split("<TopologyEntry>")[1:]:
    phones = block[block.index("<ForPhones>") + 11:block.index("</ForPhones>")].split()
    for s, st in enumerate(block.split("<State>")[1:]):
        for p in phones:
            ntrans[(int(p), s)] = st.count("<Transition>")
tr = text[text.index("<Triples>"):text.index("</Triples>")].split()[1:]
info = [None]
for i in range(int(tr[0])):
    p, s, pdf = (int(x) for x in tr[1 + 3 * i:4 + 3 * i])
    for k in range(ntrans[(p, s)]):
        info.append((p, s, k, pdf))
for line in open(sys.argv[2]):
    f = line.split()
    print(f[0], " ".join("%d:%d:%d:%d" % info[int(t)] for t in f[1:]))
