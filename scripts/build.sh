#!/usr/bin/env bash
# Installs the dependencies (Debian packages) and builds hush in build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release ${HUSH_CMAKE_FLAGS:-} >/dev/null
cmake --build build -j"$(nproc)"
