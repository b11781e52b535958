#!/usr/bin/env bash
# The demo, from a fresh clone: dependencies, data, Release build, then the examples on the Stanford bunny
# (its normals, its direction field and a picture of it). Output files go to build/demo.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/build.sh bunny_normals sources_and_sinks line_and_cross_fields bunny_polar bunny_to_sphere texture_bunny dirfield_cli
mkdir -p build/demo
data=${DIRFIELD_DATA_DIR:-$root/build/data}
build/release/examples/dirfield/dirfield info "$data/meshes/bunny00.off"
build/release/examples/bunny_normals "$data/meshes/bunny00.off" build/demo/bunny_normals.ply
# The bunny's direction field from a source on its head to a sink under its feet, and its picture.
build/release/examples/sources_and_sinks build/demo
# A curvature line field on the bunny and a cross field on a sphere.
build/release/examples/line_and_cross_fields build/demo
# The paper's Figure 5: polar coordinates, streamlines and iso-contours around the source on the head.
build/release/examples/bunny_polar build/demo
# The main job: the bunny mapped onto the unit sphere and back, with a checkerboard carried over.
build/release/examples/bunny_to_sphere build/demo
# The paper's Figures 7 and 8: textures synthesized on the bunny, oriented by its field.
build/release/examples/texture_bunny build/demo
echo "demo.sh: the outputs are in build/demo"
