# Sourced by the tests of steps/train_nnet.sh: a recipe directory $OUT/r with
# steps/ and utils/ linked, data/train (8 reference wavs of tests/data/wav as
# 4 speakers of 2 utterances), data/lang and an alignment directory
# exp/ali (the tests/data/gmm model 1.mdl and its alignments ali_1.ark).
# shellcheck shell=bash
root=$(cd "$DATA/../.." && pwd)
mkdir -p "$OUT/r/data/train" "$OUT/r/exp/ali" && cd "$OUT/r" || exit 1
ln -s "$root/egs/steps" steps && ln -s "$root/utils" utils
awk -v d="$DATA/wav" 'NR == FNR { use[$1] = 1; next } ($1 in use) { print $1, d "/" substr($2, 5) }' \
  "$DATA/gmm/text.int" "$DATA/wav/wav.scp" | sort > data/train/wav.scp
awk '{ n++; print $1, "spk" int((n + 1) / 2) }' data/train/wav.scp > data/train/utt2spk
utt2spk_to_spk2utt.pl data/train/utt2spk > data/train/spk2utt
cp -r "$DATA/gmm/lang" data/lang
cp "$DATA/gmm/1.mdl" exp/ali/final.mdl
cp "$DATA/gmm/tree" exp/ali/tree
gzip -c "$DATA/gmm/ali_1.ark" > exp/ali/ali.1.gz
