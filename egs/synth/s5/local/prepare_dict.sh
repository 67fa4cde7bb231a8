#!/usr/bin/env bash
# local/prepare_dict.sh: a dictionary directory for utils/prepare_lang.sh that
# covers every word of the given transcripts: CMUdict pronunciations where
# CMUdict has the word, espeak-ng's (mapped to ARPAbet) where it does not.
set -euo pipefail
cmudict=/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict
espeak_voice=en-us
all_words=false
usage="Usage: local/prepare_dict.sh [options] <text> [<text>...] <dict-dir>
<text> files are Kaldi transcripts (utt word word ...), uppercase words.
Writes <dict-dir>/lexicon.txt (with <unk> SPN), nonsilence_phones.txt (the 39
ARPAbet phones), silence_phones.txt (SIL SPN), optional_silence.txt (SIL) and
lexicon_espeak.txt (the words CMUdict lacked, as espeak-ng said them).
Options:
  --cmudict FILE        CMUdict (default $cmudict, from pocketsphinx-en-us)
  --espeak-voice V      espeak-ng voice for words not in CMUdict (default $espeak_voice)
  --all-words true      keep all of CMUdict, not only the transcript words
e.g.: local/prepare_dict.sh data/train/text data/dev/text data/local/dict"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -lt 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
args=("$@")
dict="${args[$(($# - 1))]}"
texts=("${args[@]:0:$(($# - 1))}")
export LC_ALL=C
err() { echo "prepare_dict.sh: $*" >&2; exit 1; }
[ -f "$cmudict" ] || err "CMUdict $cmudict not found (install pocketsphinx-en-us, or give --cmudict)"
for t in "${texts[@]}"; do [ -f "$t" ] || err "transcript $t not found"; done
command -v espeak-ng > /dev/null || err "espeak-ng not found (install espeak-ng)"
mkdir -p "$dict"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

cat "${texts[@]}" | awk '{ for (i = 2; i <= NF; i++) print $i }' | sort -u > "$tmp/words"
# CMUdict: lowercase words, alternates as word(2); stressless phones.
awk '{ w = toupper($1); sub(/\([0-9]+\)$/, "", w); $1 = w; print }' "$cmudict" | sort -u -k1,1 -k2 > "$tmp/cmu"
if "$all_words"; then cp "$tmp/cmu" "$tmp/lex"
else awk 'NR == FNR { want[$1] = 1; next } ($1 in want)' "$tmp/words" "$tmp/cmu" > "$tmp/lex"; fi
awk '{ print $1 }' "$tmp/cmu" | sort -u | comm -23 "$tmp/words" - > "$tmp/oov"
# One call for all words: each word ends a clause ("word."), and espeak-ng
# prints one line of phonemes per clause.
: > "$tmp/espeak"
if [ -s "$tmp/oov" ]; then
  tr 'A-Z' 'a-z' < "$tmp/oov" | sed 's/$/./' > "$tmp/oov.in"
  espeak-ng -q -x --sep=_ -v "$espeak_voice" -f "$tmp/oov.in" > "$tmp/oov.ph"
  [ "$(wc -l < "$tmp/oov.ph")" -eq "$(wc -l < "$tmp/oov")" ] ||
    err "espeak-ng gave $(wc -l < "$tmp/oov.ph") lines of phonemes for $(wc -l < "$tmp/oov") words"
  paste -d ' ' "$tmp/oov" "$tmp/oov.ph" > "$tmp/espeak"
fi
"$here/espeak_to_arpabet.pl" < "$tmp/espeak" > "$dict/lexicon_espeak.txt"
{ echo "<unk> SPN"; cat "$tmp/lex" "$dict/lexicon_espeak.txt"; } | sort -u > "$dict/lexicon.txt"
awk '{ for (i = 2; i <= NF; i++) print $i }' "$tmp/cmu" | sort -u > "$dict/nonsilence_phones.txt"
printf 'SIL\nSPN\n' > "$dict/silence_phones.txt"
echo SIL > "$dict/optional_silence.txt"
missing="$(awk '{ print $1 }' "$dict/lexicon.txt" | sort -u | comm -23 "$tmp/words" - | head -5 | tr '\n' ' ')"
[ -z "$missing" ] || err "words still without a pronunciation: $missing"
echo "prepare_dict.sh: $dict: $(wc -l < "$tmp/words") transcript words, $(wc -l < "$tmp/oov") from espeak-ng, $(wc -l < "$dict/lexicon.txt") lexicon entries, $(wc -l < "$dict/nonsilence_phones.txt") phones" >&2
