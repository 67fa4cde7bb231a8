# Sourced by checks: the MAE of nnet-forward's output ($1, a text archive of
# 4 columns) against columns jawOpen mouthClose mouthFunnel mouthPucker of
# $DATA/nnet-regress/bsc_cv.ark, printed to stdout.
rows() { grep -v '\[$' "$1" | tr -d ']'; }
paste -d' ' <(rows "$1") <(rows "$DATA/nnet-regress/bsc_cv.ark") | awk '
  function abs(x) { return x < 0 ? -x : x }
  NF != 10 { print "bad row: " $0 > "/dev/stderr"; exit 1 }
  { s += abs($1 - $5) + abs($2 - $6) + abs($3 - $8) + abs($4 - $9); n += 4 }
  END { printf "%.6f\n", s / n }'
