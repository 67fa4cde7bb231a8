#!/usr/bin/env bash
# utils/prepare_lang.sh: a dictionary directory to a lang directory.
set -euo pipefail
position_dependent_phones=true
usage="Usage: prepare_lang.sh [options] <dict-dir> <oov-word> <tmp-dir> <lang-dir>
<dict-dir> holds lexicon.txt (word phones...) or lexiconp.txt (word prob
phones...), silence_phones.txt and nonsilence_phones.txt (one phone set a
line: phones on one line share a tree root), optional_silence.txt (one
silence phone) and optionally extra_questions.txt. <oov-word> must be in the
lexicon (e.g. '<unk>' pronounced SPN). Writes <lang-dir>/phones.txt,
words.txt, topo (3-state left-to-right phones, 5-state silence), oov.txt,
lexiconp.txt and lexiconp_disambig.txt (with .int forms), and phones/
(silence, nonsilence, optional_silence, disambig, context_indep, sets, roots,
extra_questions, word_boundary, align_lexicon; .txt and .int; silence,
nonsilence, optional_silence and context_indep also as colon-separated .csl).
Options:
  --position-dependent-phones true|false   word-position phones _B _E _I _S (default true)
e.g.: prepare_lang.sh data/local/dict '<unk>' data/local/lang_tmp data/lang"
here="$(dirname "$0")"
. "$here/parse_options.sh"
if [ $# -ne 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
dict="$1"; oov="$2"; tmp="$3"; lang="$4"
export LC_ALL=C
[ -d "$dict" ] || { echo "prepare_lang.sh: no such dictionary directory $dict" >&2; exit 1; }
mkdir -p "$tmp"
# Built in <tmp-dir>, then moved, so that a failure leaves no half lang dir.
rm -rf "$tmp/lang"
perl "$here/lib/prepare_lang.pl" "$position_dependent_phones" "$dict" "$oov" "$tmp/lang"
rm -rf "$lang"
mkdir -p "$(dirname "$lang")"
mv "$tmp/lang" "$lang"
echo "prepare_lang.sh: wrote $lang" >&2
