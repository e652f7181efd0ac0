#!/usr/bin/env bash
# Installs every Debian package that building, running and testing Heed needs.
# Safe to run twice: apt-get install skips what is already there.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # the formatter (scripts/format.sh)
  clang-format
  # engine
  libeigen3-dev libopencv-dev libapriltag-dev nlohmann-json3-dev libsqlite3-dev
  # the simulated IP camera's H.264 link (engine/sim/link_codec.cc): FFmpeg's codecs
  libavcodec-dev libavutil-dev
  # headless rendering: EGL on Mesa's surfaceless platform, OpenGL 3.3 core
  libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  # desktop app
  qtbase5-dev libqt5charts5-dev libqt5websockets5-dev libqt5svg5-dev fonts-dejavu-core
  # the confidence plot (docs/plotting.md)
  libqcustomplot-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
  # the roslibjs conformance test of the robot link (tests/robot/js): node 18
  # on Debian 12; roslib 2.1's packages ask for 20, so npm ci below warns
  # EBADENGINE, but they work on 18 (tests/robot/CMakeLists.txt)
  nodejs
)
# Debian's npm; a node.js that ships its own npm needs no package for it.
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages already installed"
else
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# roslib (npm) for the roslibjs conformance test, at the locked version.
roslib_dir="$(cd "$(dirname "$0")/.." && pwd)/tests/robot/js"
if [ ! -f "$roslib_dir/node_modules/roslib/package.json" ]; then
  echo "setup: npm ci in tests/robot/js (roslib)"
  (cd "$roslib_dir" && npm ci --no-audit --no-fund)
fi
