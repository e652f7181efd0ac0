#!/usr/bin/env bash
# Installs every Debian package that building, running and testing Heed needs.
# Safe to run twice: apt-get install skips what is already there.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # engine
  libeigen3-dev libopencv-dev libapriltag-dev nlohmann-json3-dev libsqlite3-dev
  # headless rendering: EGL on Mesa's surfaceless platform, OpenGL 3.3 core
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  # desktop app
  qtbase5-dev libqt5charts5-dev libqt5websockets5-dev libqt5svg5-dev fonts-dejavu-core
  # the confidence plot (docs/plotting.md)
  libqcustomplot-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
