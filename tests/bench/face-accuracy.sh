#!/usr/bin/env bash
# Accuracy of bsc-fit-rgbd on rendered ground truth as the sensor noise grows.
#   tests/bench/face-accuracy.sh [num-frames]
# For each noise setting: render one utterance of subject 3 (640 x 480,
# depth at 30 fps, landmarks at 60 fps), track it with the true model, and
# print BSC MAE (51 coefficients), mean rotation error and translation error.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
frames=${1:-120}
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
work=$(mktemp -d "${TMPDIR:-/tmp}/face-acc.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
{
  bsc-make-generic-model "$root/conf/bsc_names_51.txt" generic.mdl
  bsc-make-subject generic.mdl 3 subject.mdl
  bsc-synth-trajectory --seed=21 subject.mdl 1 "$frames" ark:bsc_true.ark ark:pose_true.ark
} 2> prepare.log
echo "| depth noise at 0.6 m (mm) | landmark noise (px) | holes | BSC MAE | rotation (deg) | translation (mm) |"
echo "|---|---|---|---|---|---|"
while read -r dn ln hf; do
  rm -rf synth
  bsc-synth-rgbd --write-color=false --depth-noise="$dn" --landmark-noise="$ln" \
    --hole-fraction="$hf" subject.mdl ark:bsc_true.ark ark:pose_true.ark synth 2> synth.log
  bsc-fit-rgbd subject.mdl ark,t:synth/rgbd.list ark:bsc.ark ark:pose.ark 2> fit.log
  read -r mae rot tr < <(bsc-eval-fit ark:bsc_true.ark ark:bsc.ark ark:pose_true.ark \
    ark:pose.ark 2>/dev/null | awk '{ v[NR] = $2 } END { print v[1], v[2], v[3] }')
  printf '| %s | %s | %s%% | %.4f | %.3f | %.3f |\n' "$dn" "$ln" \
    "$(awk -v h="$hf" 'BEGIN { print h * 100 }')" "$mae" "$rot" "$tr"
done <<'LEVELS'
0 0 0
1 1 0.05
2 1 0.05
4 1 0.05
1 2 0.05
1 4 0.05
1 1 0.2
2 2 0.1
4 4 0.2
LEVELS
