#!/usr/bin/env bash
# Generates lipkit's generic face model, deterministically, into models/generic/:
#   generic.mdl   the model file (binary; bsc-copy-model --binary=false shows it as text)
#   rig/          the same model as an OBJ rig (neutral.obj, shapes/<name>.obj,
#                 bsc_names.txt, landmarks.txt) for modelling tools
# The 51 shape names and their order come from conf/bsc_names_51.txt.
# Run after `make`:  bash models/make-generic-model.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$root/models/generic
mkdir -p "$out"
"$root/bin/bsc-make-generic-model" --obj-dir="$out/rig" \
  "$root/conf/bsc_names_51.txt" "$out/generic.mdl"
