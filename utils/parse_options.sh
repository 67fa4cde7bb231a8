# utils/parse_options.sh: command-line options for lipkit shell scripts.
# shellcheck shell=bash
#
# Source it after declaring the script's options with their defaults and a
# `usage` string:
#     nj=4; use_gpu=false
#     usage="Usage: $0 [options] <data-dir>"
#     . utils/parse_options.sh
# Options come before the positional arguments; `--foo-bar v` and
# `--foo-bar=v` both set $foo_bar. An option must name a declared variable
# (so a typo is an error, not a silent new variable); a variable whose default
# is true or false accepts only true or false. `--config FILE` sources FILE
# (lines like `nj=8`). `--help` prints $usage and exits 0. `--` ends the
# options. Safe under `set -u`.

while [ $# -gt 0 ]; do
  case "$1" in
    --help|-h)
      printf '%s\n' "${usage:-Usage: $0 [options] (this script has no usage text)}"
      exit 0 ;;
    --) shift; break ;;
    --*=*) _po_opt="${1%%=*}"; _po_val="${1#*=}"; shift ;;
    --?*)
      if [ $# -lt 2 ]; then
        echo "$0: option $1 needs a value" >&2; exit 1
      fi
      _po_opt="$1"; _po_val="$2"; shift 2 ;;
    *) break ;;
  esac
  _po_var="${_po_opt#--}"; _po_var="${_po_var//-/_}"
  if ! [[ "$_po_var" =~ ^[A-Za-z_][A-Za-z0-9_]*$ ]]; then
    echo "$0: invalid option name $_po_opt" >&2; exit 1
  fi
  if [ "$_po_var" = config ]; then
    if [ ! -r "$_po_val" ]; then
      echo "$0: cannot read config file $_po_val (from --config)" >&2; exit 1
    fi
    # shellcheck disable=SC1090
    . "$_po_val"
    continue
  fi
  if [ -z "${!_po_var+set}" ]; then
    echo "$0: unknown option $_po_opt (no variable $_po_var in this script)" >&2
    printf '%s\n' "${usage:-}" >&2
    exit 1
  fi
  case "${!_po_var}" in
    true|false)
      if [ "$_po_val" != true ] && [ "$_po_val" != false ]; then
        echo "$0: option $_po_opt expects true or false, got '$_po_val'" >&2; exit 1
      fi ;;
  esac
  printf -v "$_po_var" '%s' "$_po_val"
done
unset _po_opt _po_val _po_var
true
