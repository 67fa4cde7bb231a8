# egs/synth/s5/path.sh: lipkit's programs and the shared scripts on PATH.
# shellcheck shell=bash
LIPKIT_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
export PATH="${LIPKIT_BIN:-$LIPKIT_ROOT/bin}:$PWD/utils:$PATH"
export LC_ALL=C
