#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds Heed and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# The checked-in .clang-format holds for every C++ file (a file that is not
# formatted fails here, before the build; scripts/format.sh --fix formats it).
bash scripts/format.sh --check
# Warnings are errors here, in CI's build (HEED_WERROR; off by default for a
# build by hand).
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEED_WERROR=ON
cmake --build build -j "$(nproc)"
# The rendering tests need no display: EGL on Mesa's surfaceless platform.
ctest --test-dir build --output-on-failure -j "$(nproc)"
