#!/usr/bin/env bash
# Prepares a Release build from a fresh clone: dependencies, data, configure, build (all targets, or the
# ones named as arguments). scripts/test.sh and scripts/demo.sh start with it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh
bash scripts/get-data.sh
cmake --preset release
if [ $# -gt 0 ]; then
  cmake --build --preset release -j "${DIRFIELD_JOBS:-2}" --target "$@"
else
  cmake --build --preset release -j "${DIRFIELD_JOBS:-2}"
fi
