#!/usr/bin/env bash
# Installs what arlight needs on Debian 12 (apt packages only). Uses sudo when not root.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libopenexr-dev libstb-dev libtinygltf-dev libdraco-dev libmeshoptimizer-dev libtinyobjloader-dev libglm-dev libcli11-dev nlohmann-json3-dev
  libepoxy-dev libegl-dev libgl-dev libegl1 libegl-mesa0 libgl1-mesa-dri
  libembree-dev pfstools pfstmo libopencv-dev libexif-dev libyaml-cpp-dev libtinyxml2-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libglfw3-dev libimgui-dev xvfb xauth
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format glslang-tools git
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "arlight: all build dependencies are installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "arlight: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
