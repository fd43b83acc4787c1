#!/usr/bin/env bash
# Installs every build, test and run-time dependency of Furrow from Debian 12's own packages.
# Idempotent: packages already present are skipped by apt-get; safe to run on every build.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libceres-dev
  libimgui-dev libstb-dev libglfw3-dev
  libvtk9-dev
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  libgtest-dev libgmock-dev libbenchmark-dev
  nlohmann-json3-dev libyaml-cpp-dev libcli11-dev
  liblzf-dev libnanoflann-dev pcl-tools ccache
  clang-14 libclang-rt-14-dev
  fonts-dejavu-core fonts-font-awesome
  xvfb xauth imagemagick
  opencv-doc python3-opencv python3-yaml python3-numpy python3-camera-calibration-parsers bc
  dpkg-dev file help2man lintian appstream man-db groff-base
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "furrow: all ${#packages[@]} Debian packages already installed"
  exit 0
fi

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "furrow: installing ${#missing[@]} Debian packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
