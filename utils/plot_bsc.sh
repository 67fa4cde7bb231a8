#!/usr/bin/env bash
# utils/plot_bsc.sh: draws chosen blendshape curves of one utterance over
# time as a PNG (gnuplot, pngcairo), optionally against a second archive
# (e.g. ground truth and prediction, or raw and post-processed output).
set -euo pipefail
names=conf/bsc_names_speech32.txt
compare=
compare_names=
curves=jawOpen,mouthClose,mouthPucker,mouthFunnel
frame_rate=60
labels=first,second
title=
width=1200
height=600
usage="Usage: plot_bsc.sh [options] <bsc-rspecifier> <utt-id> <out.png>
Plots the curves --curves of utterance <utt-id> of a BSC archive against
time in seconds; with --compare, the same curves of a second archive are
drawn dashed in the same colours.  Reads the archive through bsc-export
(every utterance is converted: for a large archive, pass an scp holding the
one line, e.g. \"scp:grep '^utt1 ' bsc.scp |\").
Options (default):
  --names FILE          names file of the archive ($names)
  --compare RSPECIFIER  second archive ()
  --compare-names FILE  names file of the second archive (--names)
  --curves LIST         comma-separated blendshape names ($curves)
  --frame-rate FPS      frames per second ($frame_rate)
  --labels A,B          legend suffixes for the two archives ($labels)
  --title TEXT          plot title (the utterance id)
  --width PX --height PX  image size ($width x $height)
e.g.: plot_bsc.sh --names conf/bsc_names_51.txt --compare ark:tests/data/bsc/pred32.txt --compare-names conf/bsc_names_speech32.txt ark:tests/data/bsc/ref51.txt utt1 /tmp/utt1.png"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
rspec="$1"; utt="$2"; png="$3"
err() { echo "plot_bsc.sh: $*" >&2; exit 1; }
command -v gnuplot > /dev/null || err "gnuplot not found (Debian package gnuplot-nox)"
if ! command -v bsc-export > /dev/null; then
  [ -x "$here/../bin/bsc-export" ] || err "bsc-export not found (build lipkit, or put bin/ on PATH)"
  PATH="$here/../bin:$PATH"
fi
[ -n "$compare_names" ] || compare_names="$names"
[ -n "$title" ] || title="$utt"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# Exports one archive to CSV and prints the CSV path of <utt>.
export_utt() {
  local spec="$1" nm="$2" dir="$3"
  mkdir -p "$dir"
  bsc-export --print-args=false --format=csv --frame-rate="$frame_rate" \
    --names="$nm" "$spec" "$dir" 2> "$dir.log" || { cat "$dir.log" >&2; err "bsc-export failed on $spec"; }
  [ -f "$dir/$utt.csv" ] || err "utterance '$utt' is not in $spec"
  echo "$dir/$utt.csv"
}
# Prints the 1-based CSV column of blendshape $2 in file $1.
column_of() {
  awk -F, -v n="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == n) { print i; exit } }' "$1"
}
gp_quote() { printf '"%s"' "$(printf '%s' "$1" | sed 's/[\\"]/\\&/g')"; }

a="$(export_utt "$rspec" "$names" "$tmp/a")"
b=
if [ -n "$compare" ]; then b="$(export_utt "$compare" "$compare_names" "$tmp/b")"; fi
IFS=, read -r -a curve_list <<< "$curves"
IFS=, read -r label_a label_b <<< "$labels"
[ "${#curve_list[@]}" -gt 0 ] || err "--curves is empty"
# Distinct colours (gnuplot's default 5th, yellow, is unreadable on white).
colours=('#1f77b4' '#d62728' '#2ca02c' '#9467bd' '#ff7f0e' '#8c564b' '#e377c2' '#17becf' '#7f7f7f' '#000000')
plots=()
k=0
for c in "${curve_list[@]}"; do
  lc="lc rgb '${colours[$((k % ${#colours[@]}))]}'"
  k=$((k + 1))
  ca="$(column_of "$a" "$c")"
  [ -n "$ca" ] || err "blendshape '$c' is not in $names"
  t="$c"; [ -n "$b" ] && t="$c ($label_a)"
  plots+=("$(gp_quote "$a") using 2:$ca with lines lw 2 $lc dt 1 title $(gp_quote "$t")")
  if [ -n "$b" ]; then
    cb="$(column_of "$b" "$c")"
    [ -n "$cb" ] || err "blendshape '$c' is not in $compare_names"
    plots+=("$(gp_quote "$b") using 2:$cb with lines lw 2 $lc dt 2 title $(gp_quote "$c ($label_b)")")
  fi
done
{
  echo "set terminal pngcairo size $width,$height enhanced font 'sans,11'"
  echo "set output $(gp_quote "$png")"
  echo "set datafile separator ','"
  echo "set title $(gp_quote "$title") noenhanced"
  echo "set xlabel 'time (s)'"
  echo "set ylabel 'blendshape coefficient'"
  echo "set key outside right top noenhanced"
  echo "set grid"
  echo "set yrange [*<0:1<*]"
  echo "set key autotitle columnheader"
  printf 'plot '
  ( IFS=$'\n'; echo "${plots[*]}" ) | sed '$!s/$/, \\/'
} > "$tmp/plot.gp"
# columnheader skips the header line; the explicit titles win.
gnuplot "$tmp/plot.gp" || err "gnuplot failed"
[ -s "$png" ] || err "gnuplot wrote no image to $png"
echo "plot_bsc.sh: wrote $png" >&2
