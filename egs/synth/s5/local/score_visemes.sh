#!/usr/bin/env bash
# local/score_visemes.sh: how well a system's curves read as Oculus visemes,
# against the visemes of the true phones (no model needs text for them):
# the BSCs go through bsc-to-visemes, each frame's viseme is the one with the
# largest weight, and each frame's true viseme is that of the phone at the
# frame's centre (conf/arpabet_to_oculus.txt).  Writes <out-dir>/visemes.tsv
# (frame accuracy, the share of the middle half of p, b, m frames read as
# PP, and as Rhubarb's closed mouth A by bsc-to-mouth-shapes),
# <out-dir>/confusion.tsv (rows: the truth, shares of each row),
# <out-dir>/confusion.png and the mouth-shape cues <out-dir>/mouth/<utt>.tsv.
set -euo pipefail
names=""
reading_ctm=""
frame_rate=60
usage="Usage: local/score_visemes.sh [options] <bsc-rspecifier> <phones-ctm> <out-dir>
Options:
  --names FILE      names of the BSC columns (default conf/bsc_names_speech32.txt)
  --reading-ctm CTM read the visemes from these phone times (a forced alignment:
                    local/align_phones.sh) instead of from curves; <bsc-rspecifier>
                    is then ignored (give -)
e.g.: local/score_visemes.sh ark:exp/eval/regress_am/pp+gate.ark data/av/test/phones.ctm exp/eval/visemes"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
bsc="$1"; ctm="$2"; out="$3"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "score_visemes.sh: $*" >&2; exit 1; }
[ -n "$names" ] || names="$root/conf/bsc_names_speech32.txt"
table="$root/conf/arpabet_to_oculus.txt"
[ -s "$ctm" ] || err "$ctm is missing or empty"
mkdir -p "$out"
if [ -n "$reading_ctm" ]; then
  # One-hot visemes of the reading's phones, on the truth's frames.
  [ -s "$reading_ctm" ] || err "$reading_ctm is missing or empty"
  grep -v '^#' "$root/conf/viseme_names.txt" > "$out/names.txt"
  awk -v r="$frame_rate" 'FILENAME == ARGV[1] { if (!/^#/ && NF == 2) vis[$1] = $2; next }
    FILENAME == ARGV[2] { nv++; vname[nv] = $1; next }
    FILENAME == ARGV[3] { p = toupper($5); sub(/_[BIES]$/, "", p); gsub(/[0-9]/, "", p)
      n = ++np[$1]; ps[$1, n] = $3; pe[$1, n] = $3 + $4; pv[$1, n] = vis[p]; next }
    { if (!($1 in end)) order[++nu] = $1; if ($3 + $4 > end[$1]) end[$1] = $3 + $4 }
    END { for (i = 1; i <= nu; i++) { u = order[i]; if (!(u in np)) continue; T = int(end[u] * r + 0.5); print u, "["
        for (t = 0; t < T; t++) { c = (t + 0.5) / r; v = "sil"
          for (k = 1; k <= np[u]; k++) if (c >= ps[u, k] && c < pe[u, k]) { v = pv[u, k]; break }
          line = ""; for (j = 1; j <= nv; j++) line = line " " (vname[j] == v ? 1 : 0)
          print line (t == T - 1 ? " ]" : "") } } }' \
    "$table" "$out/names.txt" "$reading_ctm" "$ctm" > "$out/visemes.txt" || err "could not read $reading_ctm"
else
  bsc-to-visemes --names="$names" --table="$root/conf/visemes_arkit.txt" --viseme-names-out="$out/names.txt" \
    "$bsc" ark,t:"$out/visemes.txt" 2> "$out/bsc-to-visemes.log" || err "bsc-to-visemes failed (see $out/bsc-to-visemes.log)"
fi
awk -v r="$frame_rate" -v tsv="$out/visemes.tsv" -v conf="$out/confusion.tsv" '
  FILENAME == ARGV[1] { if (!/^#/ && NF == 2) vis[$1] = $2; next }
  FILENAME == ARGV[2] { nv++; vname[nv] = $1; vidx[$1] = nv; next }
  FILENAME == ARGV[3] { p = toupper($5); sub(/_[BIES]$/, "", p); gsub(/[0-9]/, "", p)
    if (!(p in vis)) { printf "score_visemes.sh: phone %s (%s) is not in the table\n", $5, p > "/dev/stderr"; bad = 1; exit 1 }
    n = ++np[$1]; ps[$1, n] = $3; pe[$1, n] = $3 + $4; pv[$1, n] = vis[p]; pb[$1, n] = (vis[p] == "PP"); next }
  /\[/ { u = $1; t = 0; nutt++; if (!(u in np)) { printf "score_visemes.sh: no phones for %s\n", u > "/dev/stderr"; bad = 1; exit 1 } next }
  { row = $0; sub(/\]/, "", row); m = split(row, w, " "); if (m == 0) next
    best = 1; for (k = 2; k <= m; k++) if (w[k] + 0 > w[best] + 0) best = k
    c = (t + 0.5) / r; truth = ""
    for (k = 1; k <= np[u]; k++) if (c >= ps[u, k] && c < pe[u, k]) { truth = pv[u, k]; q = k; break }
    if (truth != "") {
      frames++; if (vname[best] == truth) hit++; cm[truth, vname[best]]++; rows[truth]++
      if (pb[u, q]) { d = pe[u, q] - ps[u, q]; if (c >= ps[u, q] + d / 4 && c < pe[u, q] - d / 4) { bil++; if (vname[best] == "PP") bilhit++ } }
    }
    t++ }
  END { if (bad) exit 1
    printf "utterances\t%d\n", nutt > tsv
    printf "frames\t%d\nviseme_accuracy\t%.4f\nbilabial_frames\t%d\nbilabial_as_PP\t%.4f\n", frames, frames ? hit / frames : 0, bil, bil ? bilhit / bil : 0 >> tsv
    printf "truth" > conf; for (j = 1; j <= nv; j++) printf "\t%s", vname[j] > conf; print "" > conf
    for (i = 1; i <= nv; i++) { printf "%s", vname[i] > conf
      for (j = 1; j <= nv; j++) printf "\t%.4f", rows[vname[i]] ? cm[vname[i], vname[j]] / rows[vname[i]] : 0 > conf
      print "" > conf } }' "$table" "$out/names.txt" "$ctm" "$out/visemes.txt" || err "scoring failed"
# The confusion matrix as a picture: rows the truth, columns the reading.
awk -F'\t' 'NR == 1 { for (j = 2; j <= NF; j++) lab[j - 2] = $j; n = NF - 1; next }
  { for (j = 2; j <= NF; j++) print NR - 2, j - 2, $j; print "" }' "$out/confusion.tsv" > "$out/confusion.dat"
labels="$(head -n 1 "$out/confusion.tsv" | cut -f 2- | tr '\t' '\n' | awk '{ printf "%s\"%s\" %d", (NR > 1 ? ", " : ""), $1, NR - 1 }')"
gnuplot -e "set terminal pngcairo size 640,600; set output '$out/confusion.png';
  set title 'visemes: truth (rows) against the reading (columns), share of each row';
  set xtics ($labels) rotate by 90 right; set ytics ($labels); set yrange [14.5:-0.5]; set xrange [-0.5:14.5]; set bmargin 6;
  set cbrange [0:1]; set palette defined (0 'white', 1 'dark-blue'); unset key;
  plot '$out/confusion.dat' using 2:1:3 with image" 2> "$out/plot.log" || err "gnuplot failed (see $out/plot.log)"
rm -f "$out/confusion.dat"
# Rhubarb's mouth shapes of the same curves: the share of p/b/m middle
# frames whose cue is A, the closed mouth (a reading from phones has no
# curves: there A is PP).
if [ -n "$reading_ctm" ]; then
  awk '$1 == "bilabial_as_PP" { print "bilabial_as_A\t" $2 }' "$out/visemes.tsv" >> "$out/visemes.tsv"
  cat "$out/visemes.tsv"; exit 0
fi
bsc-to-mouth-shapes --output-format=tsv --names="$names" --table="$root/conf/mouth_shapes_arkit.txt" \
  "$bsc" "$out/mouth" 2> "$out/bsc-to-mouth-shapes.log" || err "bsc-to-mouth-shapes failed (see $out/bsc-to-mouth-shapes.log)"
for f in "$out"/mouth/*.tsv; do
  awk -v u="$(basename "$f" .tsv)" '{ print u, $1, $2 }' "$f"
done | awk -v tsv="$out/visemes.tsv" '
  FILENAME == ARGV[1] { if ($5 ~ /^[PBM](_[BIES])?$/) { n = ++nb[$1]; bs[$1, n] = $3 + $4 / 4; be[$1, n] = $3 + 3 * $4 / 4 } next }
  { n = ++nc[$1]; ct[$1, n] = $2; cs[$1, n] = $3 }
  END { for (u in nb) for (k = 1; k <= nb[u]; k++) {
      # frames whose centre lies in the middle half of the phone
      for (t = int(bs[u, k] * 60); (t + 0.5) / 60 < be[u, k]; t++) { c = (t + 0.5) / 60; if (c < bs[u, k]) continue
        shape = ""; for (j = 1; j <= nc[u]; j++) if (ct[u, j] <= c) shape = cs[u, j]; else break
        tot++; if (shape == "A") hit++ } }
    printf "bilabial_as_A\t%.4f\n", tot ? hit / tot : 0 >> tsv }' "$ctm" -
cat "$out/visemes.tsv"
