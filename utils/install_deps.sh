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

# The npm tools under tools/, each at the versions its committed
# package-lock.json pins: the Khronos glTF validator (gltf-validator) that
# the glTF export tests run, three.js for the viewer page (tools/viewer), and
# playwright-core, which drives Debian's chromium headless in the tests of
# the viewer and the A/B test page (tools/browser).  A tool is reinstalled
# only when its installed version differs from the lock, so a machine that
# has it needs no network; npm ci takes packages from npm's cache when it can.
npm_tool() {
  local dir="$here/../tools/$1" pkg="$2" want have
  want=$(sed -n '/"node_modules\/'"$pkg"'"/,/}/s/.*"version": *"\([^"]*\)".*/\1/p' "$dir/package-lock.json")
  have=$(sed -n 's/.*"version": *"\([^"]*\)".*/\1/p' "$dir/node_modules/$pkg/package.json" 2>/dev/null || true)
  if [ -n "$want" ] && [ "$want" = "$have" ]; then
    echo "install_deps.sh: $pkg $have already installed in tools/$1"
  else
    echo "install_deps.sh: npm ci in tools/$1 ($pkg $want)"
    (cd "$dir" && npm ci --prefer-offline --no-audit --no-fund)
  fi
}
if ! command -v npm > /dev/null; then
  echo "install_deps.sh: npm not found: skipping tools/gltf-validator, tools/viewer and" \
    "tools/browser (install the Debian packages nodejs and npm; the glTF and browser" \
    "tests fail without them)" >&2
else
  npm_tool gltf-validator gltf-validator
  npm_tool viewer three
  npm_tool browser playwright-core
fi
