#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds Heed and runs the main job on the
# built-in default: the simulated demonstration of the paper's first task,
# recognised from the rendered pixels. Extra arguments go to `heed run`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$(nproc)" --target heed
exec build/app/heed run "$@"
