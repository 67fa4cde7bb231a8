#!/usr/bin/env bash
# local/score_ab_test.sh: scores the A/B test that local/make_ab_test.sh
# built.  Maps each rater's answers (answers-<rater>.tsv from the page:
# "<pair-id> left|right|same", '#' comments) back to the systems through
# <ab-dir>/key.tsv and writes to <out-dir>:
#   results.txt     raters, answers, the shares of answers that prefer A,
#                   prefer B and hear no difference (also on stdout), and
#                   the Mann-Whitney U test below
#   preference.png  the three shares as a bar chart (gnuplot, pngcairo)
#   answers.tsv     every answer: rater, pair-id, utt, answer, the system
#                   preferred (its label, or none)
#   scores_A.txt, scores_B.txt, mann_whitney.txt  the test's inputs and output
# The Mann-Whitney U test compares the scores the raters gave to system A
# with those they gave to system B, one score per answer and system: 1 when
# the answer prefers that system, 0.5 for no difference, 0 when it prefers
# the other (two-sided, compute-mann-whitney: the normal approximation with
# ties and continuity correction, as scipy.stats.mannwhitneyu does).  A
# small p-value says that one system is preferred more often than chance.
set -euo pipefail
usage="Usage: local/score_ab_test.sh <ab-dir> <answer-file>... <out-dir>
Scores raters' answer files (answers-<rater>.tsv, saved by the A/B test page)
against <ab-dir>/key.tsv (local/make_ab_test.sh).  Each file is one rater (its
name: the file name between answers- and .tsv, else the whole name).
e.g.: local/score_ab_test.sh exp/abtest ~/Downloads/answers-*.tsv exp/abtest/score"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -lt 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
ab="$1"; shift
args=("$@")
out="${args[-1]}"
unset 'args[-1]'
answers=("${args[@]}")
export LC_ALL=C
err() { echo "score_ab_test.sh: $*" >&2; exit 1; }
command -v gnuplot > /dev/null || err "gnuplot not found (Debian package gnuplot-nox)"
if ! command -v compute-mann-whitney > /dev/null; then
  bin="$(cd "$here/../../../.." && pwd)/bin"
  [ -x "$bin/compute-mann-whitney" ] || err "compute-mann-whitney not found (build lipkit, or put bin/ on PATH)"
  PATH="$bin:$PATH"
fi
key="$ab/key.tsv"
systems="$ab/systems.tsv"
[ -f "$key" ] || err "$key not found (is $ab an A/B test folder made by local/make_ab_test.sh?)"
[ -f "$systems" ] || err "$systems not found (is $ab an A/B test folder made by local/make_ab_test.sh?)"
label_a="$(awk -F'\t' '$1 == "A" { print $2 }' "$systems")"
label_b="$(awk -F'\t' '$1 == "B" { print $2 }' "$systems")"
[ -n "$label_a" ] && [ -n "$label_b" ] || err "$systems: no lines 'A <label> <dir>' and 'B <label> <dir>'"
awk -F'\t' -v a="$label_a" -v b="$label_b" -v f="$key" '
  NF != 4 || !(($3 == a && $4 == b) || ($3 == b && $4 == a)) {
    printf "score_ab_test.sh: %s line %d: expected <pair-id> <utt> %s|%s %s|%s (tab-separated), got \"%s\"\n",
      f, FNR, a, b, b, a, $0 > "/dev/stderr"; bad = 1; exit 1 }
  ($1 in seen) { printf "score_ab_test.sh: %s line %d: pair %s twice\n", f, FNR, $1 > "/dev/stderr"; bad = 1; exit 1 }
  { seen[$1] = 1 }
  END { if (!bad && FNR == 0) { printf "score_ab_test.sh: %s is empty\n", f > "/dev/stderr"; exit 1 } }' "$key" || exit 1
for f in "${answers[@]}"; do [ -f "$f" ] || err "answer file $f not found"; done
mkdir -p "$out"

# One line per answer: rater pair utt answer preferred-label.  The rater's
# name comes from the file name; each file must name known pairs once each,
# with a known answer; a pair that a file leaves out is a warning.
: > "$out/answers.tsv"
for f in "${answers[@]}"; do
  r="$(basename "$f")"; r="${r#answers-}"; r="${r%.tsv}"
  awk -F'\t' -v OFS='\t' -v f="$f" -v r="$r" '
    FILENAME == ARGV[1] { utt[$1] = $2; left[$1] = $3; right[$1] = $4; npairs++; next }
    /^[[:space:]]*(#|$)/ { next }
    {
      sub(/\r$/, "")
      n = split($0, x, /[ \t]+/)
      if (n != 2) { printf "score_ab_test.sh: %s line %d: expected <pair-id> left|right|same, got \"%s\"\n", f, FNR, $0 > "/dev/stderr"; bad = 1; exit 1 }
      p = x[1]; ans = x[2]
      if (!(p in utt)) { printf "score_ab_test.sh: %s line %d: pair %s is not in the key %s\n", f, FNR, p, ARGV[1] > "/dev/stderr"; bad = 1; exit 1 }
      if (p in done) { printf "score_ab_test.sh: %s line %d: pair %s answered twice\n", f, FNR, p > "/dev/stderr"; bad = 1; exit 1 }
      if (ans == "left") pref = left[p]
      else if (ans == "right") pref = right[p]
      else if (ans == "same") pref = "none"
      else { printf "score_ab_test.sh: %s line %d: answer \"%s\" is not left, right or same\n", f, FNR, ans > "/dev/stderr"; bad = 1; exit 1 }
      done[p] = 1; nd++
      print r, p, utt[p], ans, pref
    }
    END {
      if (bad) exit 1
      if (nd == 0) { printf "score_ab_test.sh: %s has no answers\n", f > "/dev/stderr"; exit 1 }
      if (nd < npairs) printf "score_ab_test.sh: warning: %s answers %d of the %d pairs\n", f, nd, npairs > "/dev/stderr"
    }' "$key" "$f" >> "$out/answers.tsv" || exit 1
done
nr=$(cut -f1 "$out/answers.tsv" | sort -u | wc -l)
[ "$nr" -eq ${#answers[@]} ] || err "two answer files have the same rater name ($(cut -f1 "$out/answers.tsv" | sort | uniq -d | head -n 1)); name them answers-<rater>.tsv"

# The shares, and each system's score per answer.
read -r n na nb ns < <(awk -F'\t' -v a="$label_a" -v b="$label_b" '
  { n++; if ($5 == a) na++; else if ($5 == b) nb++; else ns++ }
  END { print n, na + 0, nb + 0, ns + 0 }' "$out/answers.tsv")
awk -F'\t' -v a="$label_a" '{ print ($5 == a) ? 1 : ($5 == "none") ? 0.5 : 0 }' "$out/answers.tsv" > "$out/scores_A.txt"
awk -F'\t' -v b="$label_b" '{ print ($5 == b) ? 1 : ($5 == "none") ? 0.5 : 0 }' "$out/answers.tsv" > "$out/scores_B.txt"
compute-mann-whitney --print-args=false "$out/scores_A.txt" "$out/scores_B.txt" > "$out/mann_whitney.txt" 2> "$out/mann_whitney.log" ||
  { cat "$out/mann_whitney.log" >&2; err "compute-mann-whitney failed on $out/scores_A.txt $out/scores_B.txt"; }
u=$(awk '$1 == "U1/(n1*n2)" { print $2 }' "$out/mann_whitney.txt")
p=$(awk '$1 == "p-value" { print $2 }' "$out/mann_whitney.txt")
pct() { awk -v k="$1" -v n="$n" 'BEGIN { printf "%.1f", 100 * k / n }'; }
pa=$(pct "$na"); pb=$(pct "$nb"); ps=$(pct "$ns")
npairs=$(wc -l < "$key")
{
  echo "A/B test $ab: raters $nr, answers $n, pairs $npairs"
  printf 'A (%s) preferred\t%s%%\t%d\n' "$label_a" "$pa" "$na"
  printf 'B (%s) preferred\t%s%%\t%d\n' "$label_b" "$pb" "$nb"
  printf 'no difference\t%s%%\t%d\n' "$ps" "$ns"
  echo "Mann-Whitney U, scores of A against scores of B (1 preferred, 0.5 no difference, 0 the other preferred; one per answer), two-sided: U/(n1 n2) = $u, p = $p"
} > "$out/results.txt"
cat "$out/results.txt"

# The bar chart.
printf '"A: %s"\t%s\n"B: %s"\t%s\n"no difference"\t%s\n' "$label_a" "$pa" "$label_b" "$pb" "$ps" > "$out/preference.dat"
gp_quote() { printf '"%s"' "$(printf '%s' "$1" | sed 's/[\\"]/\\&/g')"; }
{
  echo "set terminal pngcairo size 640,420 enhanced font 'sans,11'"
  echo "set output $(gp_quote "$out/preference.png")"
  echo "set datafile separator '\t'"
  echo "set title $(gp_quote "Which video matches the speech more naturally? ($n answers, $nr raters)") noenhanced"
  echo "set ylabel 'answers (%)'"
  echo "set yrange [0:105]"
  echo "set style fill solid 0.8 border -1"
  echo "set boxwidth 0.6"
  echo "set grid ytics"
  echo "unset key"
  echo "set xtics noenhanced"
  echo "plot $(gp_quote "$out/preference.dat") using 0:2:(\$0 == 0 ? 0x1f77b4 : \$0 == 1 ? 0xd62728 : 0x7f7f7f):xtic(1) with boxes lc rgb variable, \\"
  echo "     '' using 0:(\$2 + 3):(sprintf('%.1f%%', \$2)) with labels"
} > "$out/preference.gp"
gnuplot "$out/preference.gp" 2> "$out/gnuplot.log" || { cat "$out/gnuplot.log" >&2; err "gnuplot failed on $out/preference.gp"; }
[ -s "$out/preference.png" ] || err "gnuplot wrote no image to $out/preference.png"
echo "score_ab_test.sh: wrote $out/results.txt and $out/preference.png" >&2
