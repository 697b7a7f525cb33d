#!/usr/bin/env bash
# Installs the Debian 12 packages autocage needs, if any are missing. Safe to run repeatedly.
set -euo pipefail
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libqhull-dev libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev
  libglm-dev python3-glad libstb-dev libosmesa6-dev libgl1-mesa-dri
  libglfw3-dev libimgui-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  blender
  xvfb xauth fonts-dejavu-core
  ffmpeg
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "Installing: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
