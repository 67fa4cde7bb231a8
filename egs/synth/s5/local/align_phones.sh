#!/usr/bin/env bash
# local/align_phones.sh: the phone times a text-aware tool would have: the
# transcripts of a data directory force-aligned with the GMM-HMM of the AM
# stages (steps/align_fmllr.sh with a SAT model, steps/align_si.sh with
# another), as a CTM in the corpus's own format (<utt> 1 <start> <duration>
# <phone>, word-position marks removed).  A lexicon for the directory's words
# is made as stage 0 makes the AM's (local/prepare_dict.sh: CMUdict, then
# espeak-ng), with the AM's phone set.  Utterances that do not align even
# with a retry beam of 100 are left out (up to --max-fail-frac of them), and
# counted.
set -euo pipefail
nj=1
max_fail_frac=0.7
usage="Usage: local/align_phones.sh [options] <data-dir> <lang-dir> <gmm-dir> <work-dir> <out-ctm>
<data-dir>: wav.scp, text, utt2spk, spk2utt; <lang-dir>: the AM's (its phones);
<gmm-dir>: final.mdl, tree (SAT: with final.alimdl or trans from train_sat.sh).
Options:
  --nj N            parallel alignment jobs (default $nj)
  --max-fail-frac F the share of utterances that may fail to align (default $max_fail_frac;
                    the aligned ones are counted in the last line)
e.g.: local/align_phones.sh data/av/test data/lang exp/tri3 exp/align_av_test exp/align_av_test/phones.ctm"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 5 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
data="$1"; lang="$2"; gmm="$3"; dir="$4"; ctm="$5"
export LC_ALL=C
err() { echo "align_phones.sh: $*" >&2; exit 1; }
for f in "$data/wav.scp" "$data/text" "$data/utt2spk" "$data/spk2utt" "$lang/phones.txt" "$gmm/final.mdl" "$gmm/tree"; do
  [ -s "$f" ] || err "$f is missing or empty"
done
mkdir -p "$dir/log"
dir="$(cd "$dir" && pwd)"
# A lexicon with the directory's words, on the AM's phones.
local/prepare_dict.sh "$data/text" "$dir/dict" 2> "$dir/log/dict.log" || err "prepare_dict.sh failed (see $dir/log/dict.log)"
utils/prepare_lang.sh "$dir/dict" '<unk>' "$dir/lang_tmp" "$dir/lang" > "$dir/log/lang.log" 2>&1 ||
  err "prepare_lang.sh failed (see $dir/log/lang.log)"
# The same phones and ids (the disambiguation symbols after them depend on
# the lexicon and do not reach the model).
cmp -s <(grep -v '^#' "$dir/lang/phones.txt") <(grep -v '^#' "$lang/phones.txt") ||
  err "the new lang's phones differ from $lang/phones.txt"
# GMM features as stage 1 makes them.
d="$dir/data"; mkdir -p "$d"
for f in wav.scp text utt2spk spk2utt; do cp "$data/$f" "$d/"; done
compute-mfcc --dither=0 scp:"$d/wav.scp" "ark,scp:$dir/mfcc.ark,$d/feats.scp" 2> "$dir/log/mfcc.log" ||
  err "compute-mfcc failed (see $dir/log/mfcc.log)"
compute-cmvn-stats --spk2utt=ark:"$d/spk2utt" scp:"$d/feats.scp" "ark,scp:$dir/cmvn.ark,$d/cmvn.scp" \
  2>> "$dir/log/mfcc.log" || err "compute-cmvn-stats failed (see $dir/log/mfcc.log)"
if [ -s "$gmm/final.alimdl" ] || ls "$gmm"/trans.* > /dev/null 2>&1; then
  steps/align_fmllr.sh --nj "$nj" --retry-beam 100 --max-fail-frac "$max_fail_frac" "$d" "$dir/lang" "$gmm" "$dir/ali" > "$dir/log/align.log" 2>&1 ||
    err "align_fmllr.sh failed (see $dir/log/align.log)"
else
  steps/align_si.sh --nj "$nj" --retry-beam 100 --max-fail-frac "$max_fail_frac" "$d" "$dir/lang" "$gmm" "$dir/ali" > "$dir/log/align.log" 2>&1 ||
    err "align_si.sh failed (see $dir/log/align.log)"
fi
ali-to-phones --ctm-output "$dir/ali/final.mdl" "ark:gunzip -c $dir/ali/ali.*.gz |" - 2> "$dir/log/ctm.log" |
  awk 'NR == FNR { name[$2] = $1; next } { p = name[$5]; sub(/_[BIES]$/, "", p); printf "%s 1 %.3f %.3f %s\n", $1, $3, $4, p }' \
    "$lang/phones.txt" - > "$ctm" || err "ali-to-phones failed (see $dir/log/ctm.log)"
aligned=$(awk '{ print $1 }' "$ctm" | sort -u | wc -l)
total=$(wc -l < "$d/text")
echo "align_phones.sh: $aligned of $total utterances aligned; $ctm" >&2
[ "$aligned" -gt 0 ] || err "no utterance aligned (see $dir/log/align.log)"
