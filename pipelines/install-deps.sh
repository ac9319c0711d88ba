#!/usr/bin/env bash
# Installs the Debian 12 packages gisim needs, only those that are missing.
# Prints what it installs; a no-op (and silent but for one line) when all are present.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libcgal-dev libgmsh-dev libeigen3-dev libassimp-dev nlohmann-json3-dev
  libvtk9-dev libcli11-dev libgtest-dev libhypre-dev libopenmpi-dev
  gnuplot-nox time
  xvfb ffmpeg
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run as root or install: ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
