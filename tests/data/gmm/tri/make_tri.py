#!/usr/bin/env python3
"""Writes a small hand-designed triphone tree (Kaldi text format) and an
initial triphone model whose pdfs copy the monophone model's, for the tests
of the context-dependent programs (no tree statistics needed).

  make_tri.py <mono-model-text> <phones.txt> <tree-out> <model-out-text>

Tree (context width 3, central position 1): silence (phone 1) is
context-independent; every other phone's pdf class 0 asks whether the left
phone is a vowel, class 1 is one pdf, class 2 asks whether the right phone
is silence or the utterance end (0), then whether it is a vowel.
"""
import sys

VOWELS = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY",
          "OW", "OY", "UH", "UW"}

mono_path, phones_path, tree_out, model_out = sys.argv[1:5]
phones = {}
for line in open(phones_path):
    name, pid = line.split()
    if int(pid) > 0:
        phones[int(pid)] = name
vowels = sorted(p for p, n in phones.items() if n in VOWELS)
max_phone = max(phones)

text = open(mono_path).read()
topo = text[text.index("<Topology>"):text.index("</Topology>") + len("</Topology>")]
tr = text[text.index("<Triples>"):text.index("</Triples>")].split()[1:]
n = int(tr[0])
mono_tuples = [tuple(int(x) for x in tr[1 + 3 * i:4 + 3 * i]) for i in range(n)]
lp = text[text.index("<LogProbs>"):text.index("</LogProbs>")]
logprobs = lp[lp.index("[") + 1:lp.index("]")].split()
gmm_text = text[text.index("<DIMENSION>"):]
dim_line = gmm_text[:gmm_text.index("<DiagGMM>")]
gmms = ["<DiagGMM>" + g for g in gmm_text[gmm_text.index("<DiagGMM>"):].split("<DiagGMM>")[1:]]
gmms = [g[:g.index("</DiagGMM>") + len("</DiagGMM>")] for g in gmms]

# Transitions per monophone tuple: its log-probs (tids are consecutive).
num_trans = {}
for block in topo.split("<TopologyEntry>")[1:]:
    fp = block[block.index("<ForPhones>") + 11:block.index("</ForPhones>")].split()
    states = block.split("<State>")[1:]
    for p in fp:
        for s, st in enumerate(states):
            num_trans[(int(p), s)] = st.count("<Transition>")
tid = 1
mono_lp = {}
mono_pdf = {}
for (p, s, pdf) in mono_tuples:
    k = num_trans[(p, s)]
    mono_lp[(p, s)] = logprobs[tid:tid + k]
    mono_pdf[(p, s)] = pdf
    tid += k

# The tree; pdf_class == hmm-state in these topologies.
next_pdf = [0]
leaf_src = []  # monophone pdf each new pdf copies
tuples = []


def leaf(p, s):
    pdf = next_pdf[0]
    next_pdf[0] += 1
    leaf_src.append(mono_pdf[(p, s)])
    tuples.append((p, s, pdf))
    return "CE %d" % pdf


vset = "[ " + " ".join(str(v) for v in vowels) + " ]"
by_phone = ["NULL"]
for p in range(1, max_phone + 1):
    if phones[p] == "SIL":
        nstates = sum(1 for (q, s) in num_trans if q == p) - 1
        by_phone.append("TE -1 %d ( %s )" % (nstates, " ".join(leaf(p, s) for s in range(nstates))))
        continue
    c0 = "SE 0 %s { %s %s }" % (vset, leaf(p, 0), leaf(p, 0))
    c1 = leaf(p, 1)
    c2 = "SE 2 [ 0 1 ] { %s SE 2 %s { %s %s } }" % (leaf(p, 2), vset, leaf(p, 2), leaf(p, 2))
    by_phone.append("TE -1 3 ( %s %s %s )" % (c0, c1, c2))
with open(tree_out, "w") as f:
    f.write("ContextDependency 3 1 ToPdf TE 1 %d ( %s ) \nEndContextDependency \n"
            % (max_phone + 1, "\n".join(by_phone)))

tuples.sort()
with open(model_out, "w") as f:
    f.write("<TransitionModel> \n" + topo + " \n<Triples> %d \n" % len(tuples))
    lps = ["0"]
    for (p, s, pdf) in tuples:
        f.write("%d %d %d \n" % (p, s, pdf))
        lps += mono_lp[(p, s)]
    f.write("</Triples> \n<LogProbs> \n [ %s ]\n</LogProbs> \n</TransitionModel> \n"
            % " ".join(lps))
    f.write("<DIMENSION> %s <NUMPDFS> %d \n" % (dim_line.split()[1], len(leaf_src)))
    for src in leaf_src:
        f.write(gmms[src] + " \n")
