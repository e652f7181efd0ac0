#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds Heed and runs the main job on the
# built-in default: the simulated demonstration of the paper's first task,
# recognised from the rendered pixels.
# - With a display ($DISPLAY or $WAYLAND_DISPLAY): opens the teaching
#   station, `heed gui` (extra arguments go to it).
# - Without one: `heed run` (extra arguments go to it), which also renders
#   the final window headless into OUT/window.png next to the task it wrote
#   (OUT: run's --out, default heed-run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$(nproc)" --target heed
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  exec build/app/heed gui "$@"
fi
exec build/app/heed run "$@"
