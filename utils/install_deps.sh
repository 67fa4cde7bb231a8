#!/usr/bin/env bash
# Installs the Debian packages lipkit needs (listed in utils/packages.txt,
# one per line, '#' comments), then the npm tools under tools/ from their
# committed lock files (npm ci).  Idempotent; works as root or through sudo.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mapfile -t pkgs < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$here/packages.txt" | awk '{print $1}')
if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
# npm counts as present when the command is there: NodeSource's nodejs
# package bundles it, and Debian's npm package conflicts with that nodejs.
present_otherwise() {
  case "$1" in
    npm) command -v npm > /dev/null ;;
    *) return 1 ;;
  esac
}
missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" &&
    ! present_otherwise "$p"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps.sh: all ${#pkgs[@]} packages already installed"
else
  echo "install_deps.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "install_deps.sh: done"
fi

# The Khronos glTF validator (npm gltf-validator, the version pinned in
# package-lock.json) that the glTF export tests run.  Reinstalled only when
# the installed version differs from the lock, so a machine that has it
# needs no network; npm ci takes the package from npm's cache when it can.
gv="$here/../tools/gltf-validator"
if ! command -v npm > /dev/null; then
  echo "install_deps.sh: npm not found: skipping tools/gltf-validator (install the" \
    "Debian packages nodejs and npm; the glTF tests fail without it)" >&2
else
  want=$(sed -n '/"node_modules\/gltf-validator"/,/}/s/.*"version": *"\([^"]*\)".*/\1/p' "$gv/package-lock.json")
  have=$(sed -n 's/.*"version": *"\([^"]*\)".*/\1/p' "$gv/node_modules/gltf-validator/package.json" 2>/dev/null || true)
  if [ -n "$want" ] && [ "$want" = "$have" ]; then
    echo "install_deps.sh: gltf-validator $have already installed in tools/gltf-validator"
  else
    echo "install_deps.sh: npm ci in tools/gltf-validator (gltf-validator $want)"
    (cd "$gv" && npm ci --prefer-offline --no-audit --no-fund)
  fi
fi
