#!/usr/bin/env bash
# Regenerates every picture of the README and the manual (doc/images) from the example programs: the demo
# (scripts/demo.sh) writes them to build/demo, and the ones the documents show are copied here. The
# scaling plot comes from scripts/bench.sh (benchmark/scaling and scripts/plot-scaling.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/demo.sh
for picture in bunny_field bunny_field_guided bunny_lines sphere_cross bunny_polar sphere_checkerboard \
               bunny_checkerboard texture_bunny_bark texture_bunny_leopard; do
  cp "build/demo/$picture.png" "doc/images/$picture.png"
done
echo "figures.sh: the pictures are in doc/images"
