#!/usr/bin/env bash
# local/make_av_corpus.sh: the audio-visual corpus of the synthetic world.
# Each speaker of an audio data directory (TTS voices, made by
# local/make_corpus.sh with voices the acoustic model never heard) becomes a
# subject with a face of its own.  Per subject:
#   1. a true face model: the generic model with an identity (bsc-make-subject);
#   2. a personalisation capture: RGB-D sequences of a neutral face and of
#      known expressions with the head turning (bsc-synth-trajectory
#      --fixed-expressions, bsc-synth-rgbd), from which bsc-personalize
#      estimates the subject's model starting from the generic one;
#   3. per utterance, ground-truth BSCs and head motion from the TTS phone
#      timings (phones-to-bsc: visemes, coarticulation, blinks, brows,
#      smiles; a speaking style per subject), rendered to depth, colour
#      (optional) and 2D landmarks with sensor noise (bsc-synth-rgbd);
#   4. labels fitted by bsc-fit-rgbd with the personalised model, as they
#      would be for a real capture.
# The fitted labels are the training targets; the ground truth is kept for
# evaluation only.
set -euo pipefail
seed=1
nj=2
cmd=""
width=320
height=240
expressions="jawOpen,mouthClose,mouthFunnel,mouthPucker,mouthSmileLeft,mouthSmileRight,mouthStretchLeft,mouthStretchRight,mouthRollLower,mouthRollUpper,mouthLowerDownLeft,mouthLowerDownRight,mouthUpperUpLeft,mouthUpperUpRight,mouthPressLeft,mouthPressRight,eyeBlinkLeft,eyeBlinkRight,browInnerUp"
pers_frames=20
keep_rgbd=false
write_color=false
names=""
visemes=""
usage="Usage: local/make_av_corpus.sh [options] <generic-model> <audio-data-dir> <out-dir>
<audio-data-dir> is a data directory with wav.scp, utt2spk, spk2utt, utt2dur
and phones.ctm (the TTS phone timings).  Writes, per speaker <spk>:
  <out-dir>/subjects/<spk>/true.mdl       the subject's true face model
  <out-dir>/subjects/<spk>/personal.mdl   the model bsc-personalize estimated
and for the whole set:
  <out-dir>/bsc_true.{ark,scp}   ground-truth BSCs (T x 51, 60 fps)
  <out-dir>/pose_true.{ark,scp}  ground-truth head poses (T x 6)
  <out-dir>/bsc_fit.{ark,scp}    labels fitted from the RGB-D renderings
  <out-dir>/pose_fit.{ark,scp}   fitted head poses
  <out-dir>/utt2subject_model    '<utt> <personal.mdl>' (for rendering)
  <out-dir>/fit_eval.txt         bsc-eval-fit of the labels against the truth
  <out-dir>/log/                 one log per subject
Options:
  --seed N              seed of faces, styles and motion (default $seed)
  --nj N                parallel jobs (default $nj)
  --cmd CMD             job runner (default utils/run.pl; utils/slurm.pl on a cluster)
  --width W --height H  RGB-D resolution (default ${width}x${height}; the focal
                        length scales with the width)
  --expressions LIST    personalisation expressions (default: 19 speech, eye and brow shapes)
  --pers-frames N       frames per personalisation sequence (default $pers_frames)
  --write-color BOOL    also write colour frames (default $write_color)
  --keep-rgbd BOOL      keep the rendered RGB-D directories (default $keep_rgbd: they
                        are large and deleted once fitted)
  --names FILE          names file of the model's shapes (default conf/bsc_names_51.txt)
  --visemes FILE        viseme table (default conf/visemes.txt)
e.g.: local/make_av_corpus.sh --nj 2 \$LIPKIT_ROOT/models/generic/generic.mdl data/av_train exp/av/train"
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/../utils/parse_options.sh"
if [ $# -ne 3 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
generic="$1"; data="$2"; out="$3"
export LC_ALL=C
root="$(cd "$here/../../../.." && pwd)"
[ -n "$cmd" ] || cmd="$here/../utils/run.pl"
[ -n "$names" ] || names="$root/conf/bsc_names_51.txt"
[ -n "$visemes" ] || visemes="$root/conf/visemes.txt"
err() { echo "make_av_corpus.sh: $*" >&2; exit 1; }
[ -f "$generic" ] || err "no generic model $generic (run: bash models/make-generic-model.sh)"
for f in wav.scp utt2spk spk2utt utt2dur phones.ctm; do
  [ -s "$data/$f" ] || err "$data/$f is missing or empty"
done
for b in bsc-make-subject bsc-synth-trajectory bsc-synth-rgbd bsc-personalize phones-to-bsc bsc-fit-rgbd; do
  command -v "$b" > /dev/null || err "$b not on PATH (build lipkit with make, then . ./path.sh)"
done
[[ "$nj" =~ ^[1-9][0-9]*$ ]] || err "--nj must be a positive integer, got '$nj'"
mkdir -p "$out/log" "$out/subjects"
out="$(cd "$out" && pwd)"
generic="$(cd "$(dirname "$generic")" && pwd)/$(basename "$generic")"
data="$(cd "$data" && pwd)"
awk '{ print $1 }' "$data/spk2utt" > "$out/subject_list"
num_subjects="$(wc -l < "$out/subject_list")"
fx="$(awk -v w="$width" 'BEGIN { printf "%.2f", w * 525.0 / 640.0 }')"
# The tracker's windows are in pixels, their defaults (a 6 px self-occlusion
# cell, a 4 px plane-fit radius) sized for 640 x 480; at 320 x 240 they
# covered twice as much face (14 mm cells, in which vertices near a nearer
# one were taken as hidden: 890 depth pairs a frame where 3 px cells give
# 1570).  Scale them with the width, so they cover the same millimetres
# (the plane fit at least 2 px: at 1 px, 9 pixels, a hole or two fails it;
# at 160 x 120 that left 545 depth pairs a frame where 2 px give 632).
track_opts="$(awk -v w="$width" 'BEGIN { c = int(6 * w / 640 + 0.5); r = int(4 * w / 640 + 0.5);
  if (c < 1) c = 1; if (r < 2) r = 2; printf "--visibility-cell=%d --normal-radius=%d", c, r }')"

# One subject's whole chain; run as a job, so it is a script of its own.
job="$out/subject_job.sh"
cat > "$job" << EOF
#!/usr/bin/env bash
# Written by local/make_av_corpus.sh: one subject of $out.
set -euo pipefail
export LC_ALL=C
n=\$1
spk="\$(sed -n "\${n}p" "$out/subject_list")"
d="$out/subjects/\$spk"
mkdir -p "\$d"
s=\$(( $seed * 1000 + n ))
echo "subject \$spk (seed \$s)"
bsc-make-subject "$generic" "\$s" "\$d/true.mdl"
# Personalisation capture: neutral plus one sequence per expression.
bsc-synth-trajectory --seed="\$s" --max-rotation=10 --prefix="\$spk-pers" \\
  --fixed-expressions="$expressions" "\$d/true.mdl" 1 $pers_frames \\
  ark:"\$d/pers_bsc.ark" ark:"\$d/pers_pose.ark"
bsc-synth-rgbd --seed="\$s" --width=$width --height=$height --fx=$fx --fy=$fx --write-color=false \\
  "\$d/true.mdl" ark:"\$d/pers_bsc.ark" ark:"\$d/pers_pose.ark" "\$d/pers"
bsc-personalize $track_opts --true-model="\$d/true.mdl" "$generic" ark,t:"\$d/pers/rgbd.list" \\
  ark:"\$d/pers_bsc.ark" "\$d/personal.mdl"
# Utterances: ground truth from the phone timings, a speaking style per subject.
awk -v s="\$spk" '\$2 == s { print \$1 }' "$data/utt2spk" > "\$d/utts"
awk 'NR == FNR { u[\$1] = 1; next } (\$1 in u)' "\$d/utts" "$data/phones.ctm" > "\$d/phones.ctm"
awk 'NR == FNR { u[\$1] = 1; next } (\$1 in u)' "\$d/utts" "$data/utt2dur" > "\$d/utt2dur"
style="\$(awk -v s="\$s" 'BEGIN { srand(s); printf "%.3f", 0.85 + 0.3 * rand() }')"
phones-to-bsc --seed="\$s" --articulation-scale="\$style" --names="$names" --visemes="$visemes" \\
  --utt2dur=ark,t:"\$d/utt2dur" "\$d/phones.ctm" ark:"\$d/bsc_true.ark" ark:"\$d/pose_true.ark"
bsc-synth-rgbd --seed="\$s" --width=$width --height=$height --fx=$fx --fy=$fx --write-color=$write_color \\
  "\$d/true.mdl" ark:"\$d/bsc_true.ark" ark:"\$d/pose_true.ark" "\$d/rgbd"
# An utterance whose face is lost is left out (warned about in the log);
# the set then has fewer labels than utterances.
bsc-fit-rgbd $track_opts "\$d/personal.mdl" ark,t:"\$d/rgbd/rgbd.list" ark:"\$d/bsc_fit.ark" ark:"\$d/pose_fit.ark" ||
  [ -s "\$d/bsc_fit.ark" ]
bsc-eval-fit ark:"\$d/bsc_true.ark" ark:"\$d/bsc_fit.ark" ark:"\$d/pose_true.ark" ark:"\$d/pose_fit.ark" \\
  > "\$d/fit_eval.txt"
cat "\$d/fit_eval.txt"
if ! $keep_rgbd; then rm -rf "\$d/rgbd" "\$d/pers"; fi
EOF
chmod +x "$job"
echo "make_av_corpus.sh: $num_subjects subjects of $data, logs in $out/log/subject.*.log" >&2
start="$(date +%s)"
# A line every 30 s while the subjects are fitted: how many are done, the
# rate and the time left (the jobs write fit_eval.txt when they finish).
rm -f "$out"/subjects/*/fit_eval.txt
(
  while sleep 30; do
    done_n="$(find "$out/subjects" -name fit_eval.txt 2> /dev/null | wc -l)"
    el=$(( $(date +%s) - start ))
    if [ "$done_n" -gt 0 ]; then left=" about $(( el * (num_subjects - done_n) / done_n )) s left"; else left=""; fi
    echo "make_av_corpus.sh: $done_n of $num_subjects subjects fitted after $el s;$left" >&2
  done
) &
monitor=$!
trap 'kill "$monitor" 2> /dev/null || true' EXIT
$cmd --max-jobs-run "$nj" JOB=1:"$num_subjects" "$out/log/subject.JOB.log" "$job" JOB
kill "$monitor" 2> /dev/null || true

# The set's archives, in subject order.
for a in bsc_true pose_true bsc_fit pose_fit; do
  while read -r spk; do cat "$out/subjects/$spk/$a.ark"; done < "$out/subject_list" |
    copy-matrix --print-args=false ark:- "ark,scp:$out/$a.ark,$out/$a.scp" 2> "$out/log/copy_$a.log" ||
    err "could not assemble $a (see $out/log/copy_$a.log)"
done
while read -r spk; do
  awk -v m="$out/subjects/$spk/personal.mdl" '{ print $1, m }' "$out/subjects/$spk/utts"
done < "$out/subject_list" | sort > "$out/utt2subject_model"
bsc-eval-fit ark:"$out/bsc_true.ark" scp:"$out/bsc_fit.scp" ark:"$out/pose_true.ark" scp:"$out/pose_fit.scp" \
  > "$out/fit_eval.txt" 2> "$out/log/fit_eval.log"
n_utts="$(wc -l < "$out/bsc_fit.scp")"
n_all="$(wc -l < "$data/utt2spk")"
[ "$n_utts" -eq "$n_all" ] || echo "make_av_corpus.sh: WARNING: $(( n_all - n_utts )) of $n_all utterances could not be fitted (see $out/log/)" >&2
echo "make_av_corpus.sh: $num_subjects subjects, $n_utts utterances fitted in $(( $(date +%s) - start )) s;" \
  "labels against the truth: $(tr '\n' ' ' < "$out/fit_eval.txt")" >&2
