#!/usr/bin/env bash
# utils/plot_curve.sh: draws a trainer's curve.tsv (the one format that
# nnet-train-frame, nnet-regress and nnet-train-smbr write: epoch,
# learn-rate, train-<objective>, train-acc%, heldout-<objective>,
# heldout-acc%, status, frames/s) as a PNG (gnuplot, pngcairo): the
# objective per epoch, and the frame accuracy beside it where there is one.
set -euo pipefail
title=
usage="Usage: plot_curve.sh [options] <curve.tsv> <out.png>
Plots training and held-out objective (and frame accuracy, if the curve has
it) against the epoch; '-' marks a figure a row does not have.
Options (default):
  --title TEXT          plot title (the curve's directory)
e.g.: plot_curve.sh tests/data/curve/curve.tsv /tmp/curve.png"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/parse_options.sh"
if [ $# -ne 2 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
curve="$1"; png="$2"
err() { echo "plot_curve.sh: $*" >&2; exit 1; }
command -v gnuplot > /dev/null || err "gnuplot not found (Debian package gnuplot-nox)"
[ -s "$curve" ] || err "no such file $curve"
header=$(head -1 "$curve")
if [ "$(printf '%s\n' "$header" | awk -F'\t' '{ print NF }')" != 8 ] || [[ "$header" != "# epoch	learn-rate	train-"* ]]; then
  err "$curve is not a trainer's curve.tsv (header: $header)"
fi
objective=$(printf '%s\n' "$header" | awk -F'\t' '{ sub(/^train-/, "", $3); print $3 }')
[ -n "$title" ] || title=$(basename "$(dirname "$curve")")
# The accuracy panel only if some row has a frame accuracy.
have_acc=$(awk -F'\t' '!/^#/ && ($4 != "-" || $6 != "-") { a = 1 } END { print a + 0 }' "$curve")
{
  echo 'set terminal pngcairo size '"$([ "$have_acc" = 1 ] && echo 1000 || echo 500)"',420 font ",10"'
  echo "set output \"$png\""
  echo 'set datafile separator "\t"'
  echo 'set datafile missing "-"'
  [ "$have_acc" = 1 ] && echo "set multiplot layout 1,2 title \"$title\"" || echo "set title \"$title\""
  echo 'set xlabel "epoch"'
  echo 'set grid'
  echo 'set key top right'
  echo "set ylabel \"$objective\""
  echo "plot \"$curve\" using 1:3 with linespoints title \"train\", \"\" using 1:5 with linespoints title \"held-out\""
  if [ "$have_acc" = 1 ]; then
    echo 'set key bottom right'
    echo 'set ylabel "frame accuracy (%)"'
    echo "plot \"$curve\" using 1:4 with linespoints title \"train\", \"\" using 1:6 with linespoints title \"held-out\""
    echo 'unset multiplot'
  fi
} | gnuplot
[ -s "$png" ] || err "gnuplot wrote no $png"
