#!/usr/bin/env bash
# Benchmark of bsc-fit-rgbd: frames per second at 640 x 480 depth, one thread.
#   tests/bench/face-bench.sh [num-frames] [runs]
# Renders one synthetic utterance (60 fps colour/landmarks, 30 fps depth,
# default sensor noise) with the generic model's subject 3, then times
# bsc-fit-rgbd on it `runs` times (default 5) with /usr/bin/time and prints
# the median wall-clock and CPU (user + sys) frames per second, the accuracy
# of the fit, and the peak memory.  The machine is shared: the CPU figure is
# the one that does not depend on the other jobs running.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
frames=${1:-240}
runs=${2:-5}
export PATH="$root/bin:$PATH" OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
work=$(mktemp -d "${TMPDIR:-/tmp}/face-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
{
  bsc-make-generic-model "$root/conf/bsc_names_51.txt" generic.mdl
  bsc-make-subject generic.mdl 3 subject.mdl
  bsc-synth-trajectory --seed=11 subject.mdl 1 "$frames" ark:bsc_true.ark ark:pose_true.ark
  bsc-synth-rgbd --write-color=false subject.mdl ark:bsc_true.ark ark:pose_true.ark synth
} 2> prepare.log
walls=(); cpus=(); mem=0
for r in $(seq 1 "$runs"); do
  /usr/bin/time -f '%e %U %S %M' -o time.txt \
    bsc-fit-rgbd subject.mdl ark,t:synth/rgbd.list ark:bsc.ark ark:pose.ark 2> fit.log
  read -r wall user sys kb < time.txt
  walls+=("$(awk -v f="$frames" -v t="$wall" 'BEGIN { printf "%.1f", f / t }')")
  cpus+=("$(awk -v f="$frames" -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", f / (u + s) }')")
  [ "$kb" -gt "$mem" ] && mem=$kb
done
median() { printf '%s\n' "$@" | sort -g | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
bsc-eval-fit ark:bsc_true.ark ark:bsc.ark ark:pose_true.ark ark:pose.ark 2>/dev/null > errors.txt
echo "bsc-fit-rgbd, 640x480 depth (30 fps) + landmarks (60 fps), $frames frames, $runs runs, 1 thread"
echo "  wall-clock frames/s: median $(median "${walls[@]}") (runs: ${walls[*]})"
echo "  CPU-time frames/s:   median $(median "${cpus[@]}") (runs: ${cpus[*]})"
echo "  peak memory: $((mem / 1024)) MB"
sed 's/^/  /' errors.txt
