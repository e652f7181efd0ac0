#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds Heed and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j "$(nproc)"
# The rendering tests need no display: EGL on Mesa's surfaceless platform.
ctest --test-dir build --output-on-failure -j "$(nproc)"
