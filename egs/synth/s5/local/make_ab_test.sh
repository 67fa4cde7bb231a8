#!/usr/bin/env bash
# local/make_ab_test.sh: the paper's subjective A/B test as a web page.
# Pairs two systems' videos of the same utterances (the same <utt>.mp4 in
# both folders, e.g. made by utils/make_video.sh), puts each pair's two
# videos left and right in a random order (--seed), presents the pairs in a
# random order, and writes a folder that python3 -m http.server serves:
#   index.html, abtest.js, abtest.css  the page (copied from tools/abtest/)
#   pairs.tsv     pair-id, left video, right video: all the page reads (the
#                 file names say nothing of the systems)
#   videos/<pair-id>_L.mp4, videos/<pair-id>_R.mp4
#   key.tsv       pair-id, utt, left system, right system (labels): not for
#                 the raters; local/score_ab_test.sh reads it
#   systems.tsv   A <label-a> <dir-a>, B <label-b> <dir-b>
# Each rater answers "Which video matches the speech more naturally?" with
# left, right or no difference per pair; the page then saves
# answers-<rater>.tsv (a download), which local/score_ab_test.sh scores.
set -euo pipefail
seed=1
label_a=
label_b=
link=false
shuffle=true
usage="Usage: local/make_ab_test.sh [options] <videos-dir-A> <videos-dir-B> <out-dir>
Builds an A/B test page in <out-dir> (a new folder) from the <utt>.mp4 files
that both video folders hold (the same names in both).  Serve it with
  cd <out-dir> && python3 -m http.server --bind 127.0.0.1 8000
and open http://127.0.0.1:8000/ (or ?rater=NAME) in a browser.
Options (default):
  --seed N            seed of the left/right and pair orders, a positive integer ($seed)
  --label-a NAME      name of system A in key.tsv and the scores (dir A's name)
  --label-b NAME      name of system B (dir B's name)
  --link true|false   symlink the videos instead of copying them ($link)
  --shuffle true|false  present the pairs in a random order, else by utterance ($shuffle)
e.g.: local/make_ab_test.sh --seed 3 exp/videos/regress_am exp/videos/regress_random exp/abtest"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
dir_a="$1"; dir_b="$2"; out="$3"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
page="$root/tools/abtest"
err() { echo "make_ab_test.sh: $*" >&2; exit 1; }
[[ "$seed" =~ ^[1-9][0-9]{0,8}$ ]] || err "--seed must be a positive integer below 10^9, got '$seed'"
for d in "$dir_a" "$dir_b"; do [ -d "$d" ] || err "video folder '$d' not found"; done
[ -n "$label_a" ] || label_a="$(basename "$(cd "$dir_a" && pwd)")"
[ -n "$label_b" ] || label_b="$(basename "$(cd "$dir_b" && pwd)")"
for l in "$label_a" "$label_b"; do
  [[ "$l" =~ ^[A-Za-z0-9._+-]+$ ]] || err "system label '$l' must be letters, digits, . _ + - (use --label-a/--label-b)"
done
[ "$label_a" != "$label_b" ] || err "both systems are called '$label_a' (use --label-a/--label-b)"
for f in index.html abtest.js abtest.css; do [ -f "$page/$f" ] || err "$page/$f not found"; done
if [ -e "$out/key.tsv" ]; then
  err "$out already holds an A/B test ($out/key.tsv): remove it or choose another <out-dir>"
fi

# The utterances: every <utt>.mp4 of A, which B must have too, and no more.
list() { (cd "$1" && find . -maxdepth 1 -name '*.mp4' \( -type f -o -type l \) | sed 's|^\./||; s|\.mp4$||' | sort); }
utts_a="$(list "$dir_a")" || err "cannot read $dir_a"
utts_b="$(list "$dir_b")" || err "cannot read $dir_b"
[ -n "$utts_a" ] || err "no .mp4 files in $dir_a"
mapfile -t utts <<< "$utts_a"
only_a="$(comm -23 <(echo "$utts_a") <(echo "$utts_b"))"
only_b="$(comm -13 <(echo "$utts_a") <(echo "$utts_b"))"
[ -z "$only_a" ] || err "$dir_b/$(head -n 1 <<< "$only_a").mp4 not found (it is in $dir_a; both folders need the same utterances)"
[ -z "$only_b" ] || err "$dir_a/$(head -n 1 <<< "$only_b").mp4 not found (it is in $dir_b; both folders need the same utterances)"
for u in "${utts[@]}"; do
  [[ "$u" =~ ^[A-Za-z0-9._+-]+$ ]] || err "$dir_a/$u.mp4: utterance names must be letters, digits, . _ + -"
done

# Order and sides from the seed with the Park-Miller generator (exact in
# awk's doubles, so every awk gives the same test from the same seed; the
# number of warm-up draws depends on the seed, so that near seeds do not
# give scaled copies of one stream): a Fisher-Yates shuffle of the pairs
# (when --shuffle), then the sides, balanced (A on the left in half the
# pairs, the odd one by a draw) and shuffled, so that neither system is
# favoured by its place on the screen.
mkdir -p "$out/videos"
width=${#utts[@]}; width=${#width}; [ "$width" -ge 3 ] || width=3
printf '%s\n' "${utts[@]}" | awk -v seed="$seed" -v shuffle="$shuffle" -v w="$width" \
    -v a="$label_a" -v b="$label_b" '
  function draw() { x = (x * 16807) % 2147483647; return x / 2147483647 }
  { u[++n] = $1 }
  END {
    x = seed
    for (i = 0; i < 10 + seed % 97; i++) draw()
    if (shuffle == "true")
      for (i = n; i > 1; i--) { j = 1 + int(draw() * i); t = u[i]; u[i] = u[j]; u[j] = t }
    for (i = 1; i <= n; i++) aleft[i] = (i <= int(n / 2))
    if (n % 2 == 1) aleft[n] = (draw() < 0.5)
    for (i = n; i > 1; i--) { j = 1 + int(draw() * i); t = aleft[i]; aleft[i] = aleft[j]; aleft[j] = t }
    for (i = 1; i <= n; i++) {
      id = sprintf("p%0" w "d", i)
      if (aleft[i]) print id "\t" u[i] "\t" a "\t" b
      else print id "\t" u[i] "\t" b "\t" a
    }
  }' > "$out/key.tsv"
printf 'A\t%s\t%s\nB\t%s\t%s\n' "$label_a" "$(cd "$dir_a" && pwd)" "$label_b" "$(cd "$dir_b" && pwd)" > "$out/systems.tsv"

# The videos under names that do not tell the systems apart.
: > "$out/pairs.tsv"
while IFS=$'\t' read -r id utt left right; do
  for side in L R; do
    if [ $side = L ]; then sys="$left"; else sys="$right"; fi
    if [ "$sys" = "$label_a" ]; then src="$dir_a/$utt.mp4"; else src="$dir_b/$utt.mp4"; fi
    dst="$out/videos/${id}_$side.mp4"
    rm -f "$dst"
    if $link; then
      ln -s "$(cd "$(dirname "$src")" && pwd)/$utt.mp4" "$dst" || err "cannot link $src to $dst"
    else
      cp "$src" "$dst" || err "cannot copy $src to $dst"
    fi
  done
  printf '%s\tvideos/%s_L.mp4\tvideos/%s_R.mp4\n' "$id" "$id" "$id" >> "$out/pairs.tsv"
done < "$out/key.tsv"
cp "$page/index.html" "$page/abtest.js" "$page/abtest.css" "$out/"
n=${#utts[@]}
nl=$(awk -v a="$label_a" '$3 == a { k++ } END { print k + 0 }' "$out/key.tsv")
echo "make_ab_test.sh: $n pairs in $out (A = $label_a on the left in $nl of them, seed $seed); serve it with" >&2
echo "  cd $out && python3 -m http.server --bind 127.0.0.1 8000   and open http://127.0.0.1:8000/" >&2
