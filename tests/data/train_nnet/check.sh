# Sourced by the checks of the steps/train_nnet.sh tests: the outputs of
# exp/dnn in $OUT/r exist and are sane. $epochs: the epochs the log reports.
# shellcheck shell=bash disable=SC2154
d="$OUT/r/exp/dnn"
for f in final.nnet pdf_counts curve.tsv curve.png final.mdl ali.gz nnet.proto; do
  [ -s "$d/$f" ] || { echo "missing $d/$f"; exit 1; }
done
# The model is readable and classifies into the alignment model's pdfs.
nnet-info "$d/final.nnet" > "$OUT/info"
pdfs=$(gmm-info "$d/final.mdl" | awk '/number of pdfs/ { print $4 }')
grep -qx "output-dim $pdfs" "$OUT/info" || { echo "nnet-info does not show $pdfs outputs"; cat "$OUT/info"; exit 1; }
# pdf_counts: one count per pdf, summing to the frames of the targets.
awk -v n="$pdfs" 'NR == FNR { for (i = 2; i <= NF; i++) f++; next }
  { if ($1 != "[" || $NF != "]") { print "pdf_counts is not a text vector"; exit 1 }
    if (NF - 2 != n) { print "pdf_counts has " NF - 2 " entries, want " n; exit 1 }
    for (i = 2; i < NF; i++) s += $i
    if (s != f) { print "pdf_counts sums to " s ", targets have " f " frames"; exit 1 } }' \
  "$d/pdf.ark" "$d/pdf_counts"
# nnet-forward takes the counts as --prior.
nnet-forward --prior="$d/pdf_counts" "$d/final.nnet" "scp:$d/data/cv/feats.scp" ark:/dev/null
# The curve: a header, epoch 0, then one row per epoch in epoch order.
[ "$(grep -c '^#' "$d/curve.tsv")" -eq 1 ]
awk -F'\t' -v want="$epochs" -v pdfs="$pdfs" '!/^#/ {
    if ($1 != n) { print "row " n " is epoch " $1; exit 1 }
    if (NF != 8) { print "row " n " has " NF " fields"; exit 1 }
    if (n == 0) acc0 = $6
    if ($7 == "accepted") best = $6
    n++ }
  END { if (n != want + 1) { print n - 1 " epochs in the curve, want " want; exit 1 }
        if (!(best > acc0 && best > 100 / pdfs)) {
          print "held-out accuracy " best "% not above the initial " acc0 "% and chance " 100 / pdfs "%"; exit 1 } }' \
  "$d/curve.tsv"
head -c 8 "$d/curve.png" | od -An -c | grep -q 'P   N   G'
# stdout: one line per row of the curve, in its order (epoch 0 the initial
# model), in the format of steps/lib/curve_lines.sh, then the best held-out
# accuracy and the plot.
awk -F'\t' '!/^#/ { print "steps/train_nnet.sh: epoch " $1 ":" }' "$d/curve.tsv" > "$OUT/want_epochs"
grep -o '^steps/train_nnet.sh: epoch [0-9]*:' "$OUT/stdout" | diff - "$OUT/want_epochs"
grep -Eq '^steps/train_nnet.sh: epoch 0: initial model, held-out loss [0-9.]+ \([0-9.]+%\)$' "$OUT/stdout"
grep -Eq '^steps/train_nnet.sh: epoch 1: lr [0-9.e-]+, train loss [0-9.]+ \([0-9.]+% frames right\), held-out loss [0-9.]+ \([0-9.]+%\), (accepted|rejected), [0-9.]+ frames/s$' "$OUT/stdout"
grep -Eq '^steps/train_nnet.sh: best held-out accuracy [0-9.]+% \(epoch [0-9]+\) of the epochs not rejected; curve plot: exp/dnn/curve.png$' "$OUT/stdout"
