#!/usr/bin/env bash
# local/evaluate.sh: scores BSC regressors on held-out subjects against the
# ground truth of the synthetic world (never seen in training: the networks
# learnt from fitted labels).  Per regressor, on raw and on post-processed
# output:
#   MAE over the 32 speech shapes (the paper's Table 2), also against the
#   fitted labels; lip vertex error (mean over frames of the largest lip
#   vertex error, mm); lip closure at bilabials (p, b, m) and in pauses of
#   at least 150 ms; lips apart in the middle of vowels; correlation of
#   predicted and true mouth opening (bsc-eval-lips on the face model).  A
#   constant predictor (the training labels' mean) is the floor every model
#   must beat; the fitted labels themselves are scored the same way (the
#   diagnosis: closure lost in the labels, the regressor or the post-
#   processing), and a per-subject table gives each test subject's label
#   and pose error.  With two regressors, compute-mann-whitney says whether
#   their per-utterance errors differ.
set -euo pipefail
face=""
train_labels=""
postprocess_config=""
paper_config=""
rest_gate=true
open_mm=3
min_pause=0.15
usage="Usage: local/evaluate.sh [options] <av-data-dir> <av-labels-dir> <out-dir> <regressor-dir>...
<av-data-dir>: feats.scp (60 fps filterbanks) and phones.ctm of the test
subjects; <av-labels-dir>: bsc_true.scp and bsc_fit.scp (local/make_av_corpus.sh);
each <regressor-dir>: final.nnet and target_names.txt.
Writes <out-dir>/<name>/ per regressor (predictions, tables, per-utterance
errors) and <out-dir>/results.md and results.tsv (one row per system).
Options:
  --face MODEL            face model for the lip metrics (default models/generic/generic.mdl)
  --train-labels RSPEC    training labels for the constant baseline (their mean; 51 columns)
  --postprocess-config F  bsc-postprocess options of the '+pp' rows (default: each
                          <regressor-dir>/postprocess.conf, else conf/bsc_postprocess.conf)
  --paper-config F        the paper's settings (scale 1.5, pucker and funnel 2.5;
                          default conf/bsc_postprocess_paper.conf): the '+pp_paper' rows
  --rest-gate BOOL        also score '+pp+gate': the acoustic model's gates (<regressor-dir>/vad/,
                          local/am_gates.sh): the face at rest where it hears silence, the
                          lips closed where it hears p, b, m; for a regressor without vad/,
                          at rest in the pauses of the test audio's energy VAD (default $rest_gate)
  --open-mm MM            lips apart: an opening of at least this (default $open_mm)
  --min-pause S           pauses scored: at least this long, seconds (default $min_pause)
e.g.: local/evaluate.sh --train-labels scp:exp/av/train/bsc_fit.scp data/av/test_fb60 exp/av/test exp/eval exp/regress_am exp/regress_rand"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -lt 4 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
data="$1"; labels="$2"; out="$3"; shift 3
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
err() { echo "evaluate.sh: $*" >&2; exit 1; }
[ -n "$face" ] || face="$root/models/generic/generic.mdl"
default_pp="$root/conf/bsc_postprocess.conf"
[ -n "$paper_config" ] || paper_config="$root/conf/bsc_postprocess_paper.conf"
n51="$root/conf/bsc_names_51.txt"
s32="$root/conf/bsc_names_speech32.txt"
for f in "$data/feats.scp" "$data/phones.ctm" "$labels/bsc_true.scp" "$labels/bsc_fit.scp" "$face"; do
  [ -s "$f" ] || err "$f is missing or empty"
done
mkdir -p "$out/log"
if $rest_gate; then
  [ -s "$data/wav.scp" ] || err "$data/wav.scp is missing (needed for --rest-gate true)"
  compute-mfcc --frame-rate=60 --dither=0 scp:"$data/wav.scp" ark:- 2> "$out/log/vad.log" |
    compute-vad ark:- ark:"$out/vad.ark" 2>> "$out/log/vad.log" || err "voice activity detection failed (see $out/log/vad.log)"
fi

# Scores one prediction archive ($2, names $3) as system $1 into $out/$1.
score() {
  local name="$1" pred="$2" names="$3" d="$out/$1"
  compute-bsc-error --length-tolerance=2 --ref-names="$n51" --pred-names="$names" --subset="$s32" \
    --per-utt-wspecifier=ark,t:"$d/mae_utt.txt" scp:"$labels/bsc_true.scp" "$pred" \
    > "$d/mae.txt" 2> "$d/log.mae"
  compute-bsc-error --length-tolerance=2 --ref-names="$n51" --pred-names="$names" --subset="$s32" \
    scp:"$labels/bsc_fit.scp" "$pred" > "$d/mae_vs_fit.txt" 2> "$d/log.mae_fit"
  bsc-eval-lips --length-tolerance=2 --ref-names="$n51" --pred-names="$names" \
    --open-mm="$open_mm" --min-pause="$min_pause" \
    --per-utt-wspecifier=ark,t:"$d/lve_utt.txt" "$face" scp:"$labels/bsc_true.scp" "$pred" \
    "$data/phones.ctm" > "$d/lips.txt" 2> "$d/log.lips"
  local mae maef
  mae="$(awk '$1 == "OVERALL" { print $2 }' "$d/mae.txt")"
  maef="$(awk '$1 == "OVERALL" { print $2 }' "$d/mae_vs_fit.txt")"
  awk -v n="$name" -v mae="$mae" -v maef="$maef" '
    { v[$1] = $2 }
    function f(x) { return (x == "nan" || x == "") ? "nan" : sprintf("%.3f", x) }
    END { printf "%s\t%.4f\t%.4f\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n", n, mae, maef,
            f(v["lip-vertex-error-mm"]), f(v["mouth-opening-corr"]), f(v["bilabial-closure-pred"]),
            f(v["bilabial-closure-ref"]), f(v["vowel-opening-pred"]), f(v["vowel-opening-ref"]),
            f(v["pause-closure-pred"]), f(v["pause-closure-ref"]) }' \
    "$d/lips.txt" >> "$out/results.tsv"
}

printf 'system\tmae_true\tmae_fit\tlip_vertex_mm\topening_corr\tbilabial_closed\tbilabial_closed_truth\tvowel_open\tvowel_open_truth\tpause_closed\tpause_closed_truth\n' \
  > "$out/results.tsv"
systems=()
pp_used=()
# The fitted labels (the regressors' targets) scored as a prediction of the
# 32 speech shapes: what the regressors could at best learn from.
d="$out/fitted_labels"; mkdir -p "$d"
bsc-map-names --from-names="$n51" --to-names="$s32" scp:"$labels/bsc_fit.scp" ark:"$d/pred.ark" \
  2> "$d/log.map" || err "could not read $labels/bsc_fit.scp (see $d/log.map)"
score fitted_labels ark:"$d/pred.ark" "$s32"
if [ -n "$train_labels" ]; then
  # The constant baseline: every frame the mean of the training labels.
  d="$out/mean"; mkdir -p "$d"
  bsc-map-names --from-names="$n51" --to-names="$s32" "$train_labels" ark,t:- 2> "$d/log.map" |
    awk '/\[/ { next } { sub(/\]/, ""); for (i = 1; i <= NF; i++) s[i] += $i; n++; nc = NF }
         END { for (i = 1; i <= nc; i++) printf "%s%.6f", (i > 1 ? " " : ""), s[i] / n; print "" }' \
    > "$d/mean.txt"
  [ -s "$d/mean.txt" ] || err "could not read --train-labels $train_labels (see $d/log.map)"
  feat-to-len --print-args=false scp:"$data/feats.scp" ark,t:- 2> /dev/null |
    awk 'NR == FNR { m = $0; next } { print $1, "["; for (t = 0; t < $2; t++) print " " m (t == $2 - 1 ? " ]" : "") }' \
      "$d/mean.txt" - > "$d/pred.txt"
  score mean ark:"$d/pred.txt" "$s32"
fi
for r in "$@"; do
  name="$(basename "$r")"
  for f in "$r/final.nnet" "$r/target_names.txt"; do [ -s "$f" ] || err "$f is missing"; done
  d="$out/$name"; mkdir -p "$d"
  echo "evaluate.sh: $name on $(wc -l < "$data/feats.scp") test utterances; logs in $d" >&2
  nnet-forward "$r/final.nnet" scp:"$data/feats.scp" ark:"$d/raw.ark" 2> "$d/log.forward" ||
    err "nnet-forward failed (see $d/log.forward)"
  score "$name" ark:"$d/raw.ark" "$r/target_names.txt"
  pp="$postprocess_config"
  if [ -z "$pp" ]; then pp="$default_pp"; [ -s "$r/postprocess.conf" ] && pp="$r/postprocess.conf"; fi
  pp_used+=("$name: $(grep -v '^#' "$pp" | tr '\n' ' ')")
  variants=("pp_paper $paper_config" "pp $pp")
  gates="--vad-rspecifier=ark:$out/vad.ark"
  if $rest_gate && [ -s "$r/vad/closure_pose.txt" ]; then
    # The AM's own decisions: the face at rest where it hears silence, the
    # lips closed where it hears p, b, m.
    # Once per acoustic model: the regressors of a run carry the same one.
    key="$(cat "$r"/vad/{am.nnet,final.mdl,silence.csl,bilabial.csl,silence.conf,bilabial.conf} "$data/feats.scp" | md5sum | cut -c1-12)"
    g="$out/am_gates_$key"
    if [ ! -s "$g.bilabial.ark" ]; then
      "$here/am_gates.sh" "$r/vad" scp:"$data/feats.scp" "$g" 2> "$d/log.am_gates" ||
        err "the AM's gates failed (see $d/log.am_gates)"
    fi
    gates="--vad-rspecifier=ark:$g.amvad.ark --closure-rspecifier=ark:$g.bilabial.ark --closure-pose=$(cat "$r/vad/closure_pose.txt")"
  fi
  $rest_gate && variants+=("pp+gate $pp $gates")
  for v in "${variants[@]}"; do
    read -r tag conf gate <<< "$v"
    # shellcheck disable=SC2086
    bsc-postprocess --config="$conf" $gate --names="$r/target_names.txt" ark:"$d/raw.ark" \
      ark:"$d/$tag.ark" 2> "$d/log.$tag" || err "bsc-postprocess failed (see $d/log.$tag)"
    mkdir -p "$out/$name+$tag"
    score "$name+$tag" ark:"$d/$tag.ark" "$r/target_names.txt"
  done
  systems+=("$name")
done

# Per test subject: the fitted labels' error against the truth (32 speech
# shapes) and the head pose error of the fit.
utt2spk="$data/utt2spk"
if [ -s "$utt2spk" ]; then
  awk 'NR == FNR { s[$1] = $2; next } ($1 in s) { sum[s[$1]] += $2; n[s[$1]]++ }
       END { for (k in sum) printf "%s\t%.4f\t%d\n", k, sum[k] / n[k], n[k] }' \
    "$utt2spk" "$out/fitted_labels/mae_utt.txt" | sort > "$out/subjects.tsv.tmp"
  printf 'subject\tlabel_mae\tutterances\trot_err_deg\ttrans_err_mm\n' > "$out/subjects.tsv"
  while IFS=$'\t' read -r spk m n; do
      fe="$labels/subjects/$spk/fit_eval.txt"
      rot="$(awk '$1 == "rotation-deg" { print $2 }' "$fe" 2> /dev/null)"
      tr="$(awk '$1 == "translation-mm" { print $2 }' "$fe" 2> /dev/null)"
      printf '%s\t%s\t%s\t%s\t%s\n' "$spk" "$m" "$n" "${rot:-nan}" "${tr:-nan}"
  done < "$out/subjects.tsv.tmp" >> "$out/subjects.tsv"
  rm -f "$out/subjects.tsv.tmp"
fi

{
  echo "| system | MAE vs truth | MAE vs fitted labels | lip vertex error (mm) | mouth-opening corr. | closed at p/b/m | open at vowels | closed in pauses |"
  echo "|---|---|---|---|---|---|---|---|"
  awk -F'\t' 'function c(x) { return x == "nan" ? "-" : x }
    NR > 1 { printf "| %s | %s | %s | %s | %s | %s (truth %s) | %s (truth %s) | %s (truth %s) |\n",
             $1, $2, $3, c($4), c($5), c($6), c($7), c($8), c($9), c($10), c($11) }' \
    "$out/results.tsv"
  echo
  echo "MAE over the 32 speech shapes, against the ground truth of $(wc -l < "$data/feats.scp") test utterances;"
  echo "'+pp' is after bsc-postprocess, each regressor with its settings chosen on the dev subjects:"
  printf '  %s;\n' "${pp_used[@]}"
  echo "'+pp_paper' with the paper's settings ($(grep -v '^#' "$paper_config" | tr '\n' ' '));"
  if $rest_gate; then echo "'+pp+gate' is '+pp' with the acoustic model's gates: the face at rest where it hears silence, the lips closed where it hears p, b, m (compute-vad-from-posteriors, bsc-postprocess --vad-rspecifier --closure-rspecifier; the test audio's energy VAD for a regressor without vad/)."; fi
  echo "'fitted_labels' are the training targets of the test subjects (fitted from their RGB-D) scored as a prediction."
  echo "Closed: opening below 2 mm at the middle half of p/b/m and in pauses of at least $min_pause s;"
  echo "open: at least $open_mm mm at the middle half of vowels."
  if [ -s "$out/subjects.tsv" ]; then
    echo
    echo "| test subject | fitted-label MAE | utterances | head rotation error (deg) | translation error (mm) |"
    echo "|---|---|---|---|---|"
    awk -F'\t' 'NR > 1 { printf "| %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5 }' "$out/subjects.tsv"
  fi
  if [ "${#systems[@]}" -ge 2 ]; then
    a="${systems[0]}"; b="${systems[1]}"
    for m in mae_utt lve_utt; do
      p="$(compute-mann-whitney --column=2 "$out/$a/$m.txt" "$out/$b/$m.txt" 2> "$out/log/mw_$m.log" |
        awk '$1 == "p-value" { print $2 }')"
      u="$(compute-mann-whitney --column=2 "$out/$a/$m.txt" "$out/$b/$m.txt" 2> /dev/null |
        awk '$1 == "U1/(n1*n2)" { print $2 }')"
      echo "Mann-Whitney U on per-utterance ${m%_utt} (raw output), $a vs $b: U/(n1 n2) = $u, two-sided p = $p."
    done
  fi
  if [ -n "$train_labels" ] && [ "${#systems[@]}" -ge 1 ]; then
    a="${systems[0]}"
    awk -F'\t' -v a="$a" '$1 == "mean" { m = $4 } $1 == a { x = $4 } $1 == a "+pp" { y = $4 }
      END { if (m > 0) printf "Lip vertex error of %s against the mean predictor: %.1f%% lower raw, %.1f%% lower post-processed.\n", a, 100 * (1 - x / m), 100 * (1 - y / m) }' \
      "$out/results.tsv"
    p="$(compute-mann-whitney --column=2 "$out/$a/lve_utt.txt" "$out/mean/lve_utt.txt" 2> /dev/null | awk '$1 == "p-value" { print $2 }')"
    echo "Mann-Whitney U on per-utterance lve, $a vs mean: two-sided p = $p."
  fi
} > "$out/results.md"
cat "$out/results.md"
