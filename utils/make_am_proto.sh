#!/usr/bin/env bash
# utils/make_am_proto.sh: the acoustic model's network prototype for
# nnet-init, the paper's by default: 21 frames of 40 log mel bins, a
# time-frequency convolution (128 filters of 21x8), five 1024-unit SELU
# layers, a 512-unit linear bottleneck and a softmax over the pdfs.
set -euo pipefail
feat_dim=40
splice=10
left_context=      # empty: --splice
right_context=     # empty: --splice
conv_filters=128
conv_patch_bins=8
num_hidden=5
hidden_dim=1024
bottleneck_dim=512
usage="Usage: utils/make_am_proto.sh [options] <num-pdfs> > am.proto
Options (default):
  --feat-dim N          input features per frame ($feat_dim)
  --splice N            frames of context on each side ($splice)
  --left-context N      frames before the current one (default: --splice)
  --right-context N     frames after it (default: --splice): the look-ahead of live
                        lip sync, e.g. --left-context 15 --right-context 5 (21 frames)
  --conv-filters N      filters of the time-frequency convolution, 0: none ($conv_filters)
  --conv-patch-bins N   mel bins a filter spans ($conv_patch_bins)
  --num-hidden N        fully connected SELU layers ($num_hidden)
  --hidden-dim N        their width ($hidden_dim)
  --bottleneck-dim N    linear bottleneck before the softmax, 0: none ($bottleneck_dim)
e.g.: utils/make_am_proto.sh --hidden-dim 256 --num-hidden 2 127 > am.proto"
. "$(dirname "$0")/parse_options.sh"
if [ $# -ne 1 ]; then printf '%s\n' "$usage" >&2; exit 1; fi
num_pdfs=$1
[ -n "$left_context" ] || left_context=$splice
[ -n "$right_context" ] || right_context=$splice
for v in num_pdfs feat_dim splice left_context right_context conv_filters conv_patch_bins num_hidden hidden_dim bottleneck_dim; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || { echo "make_am_proto.sh: ${v//_/-} must be a non-negative integer, got '${!v}'" >&2; exit 1; }
done
[ "$num_pdfs" -gt 0 ] && [ "$feat_dim" -gt 0 ] || { echo "make_am_proto.sh: <num-pdfs> and --feat-dim must be positive" >&2; exit 1; }
echo "<NnetProto>"
echo "<GlobalNormalize> <InputDim> $feat_dim"
echo "<Splice> <LeftContext> $left_context <RightContext> $right_context"
if [ "$conv_filters" -gt 0 ]; then
  echo "<TimeFreqConvolution> <NumFrames> $((left_context + right_context + 1)) <PatchBins> $conv_patch_bins <PatchStep> 1 <NumFilters> $conv_filters"
  echo "<Selu>"
fi
for _ in $(seq "$num_hidden"); do
  echo "<AffineTransform> <OutputDim> $hidden_dim"
  echo "<Selu>"
done
if [ "$bottleneck_dim" -gt 0 ]; then echo "<LinearTransform> <OutputDim> $bottleneck_dim"; fi
echo "<AffineTransform> <OutputDim> $num_pdfs"
echo "<Softmax>"
echo "</NnetProto>"
