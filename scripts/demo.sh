#!/usr/bin/env bash
# The demo, from a fresh clone: dependencies, data, Release build, then the main example on the Stanford
# bunny. Output files go to build/demo.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/build.sh bunny_normals dirfield_cli
mkdir -p build/demo
data=${DIRFIELD_DATA_DIR:-$root/build/data}
build/release/examples/dirfield/dirfield info "$data/meshes/bunny00.off"
build/release/examples/bunny_normals "$data/meshes/bunny00.off" build/demo/bunny_normals.ply
