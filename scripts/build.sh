#!/usr/bin/env bash
# Configure and build gouge (Release) into build/. Extra arguments go to cmake's configure
# step, e.g. scripts/build.sh -DGOUGE_NATIVE=OFF for a portable build (default: -march=native).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
