#!/usr/bin/env bash
# Runs every command of the dirfield program on the bunny (and, for the map, onto a sphere scan) with fixed
# arguments and 2 threads, and prints the SHA-256 of each output: what a change that keeps the behaviour
# must keep to the bit. With --check FILE it compares against FILE (test/output_hashes.txt, run by ctest
# as cli_output_hashes) and lists every output that differs.
#   scripts/output-hashes.sh DIRFIELD_EXECUTABLE DATA_DIR [--check FILE]
set -euo pipefail
cli=$(realpath "$1")
expected=${4:+$(realpath "$4")}
cd "$2"  # the data folder: inputs by relative names, so that messages naming them do not depend on it
bunny=meshes/bunny00.off
sphere=points_3/sphere_20k_normal.xyz
pattern=patterns/pine.pat
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
discs="--source -0.33,0.296,0.13,0.05 --sink -0.26,-0.49,0,0.05"
run() {  # NAME COMMAND ARGUMENTS...: the command's stdout goes to NAME.txt
  local name=$1
  shift
  "$cli" "$@" --threads 2 > "$out/$name.txt"
}
run info info "$bunny"
run normals normals "$bunny" "$out/normals.ply"
run field field "$bunny" "$out/field.ply" $discs --passes 5
run field_guided field "$bunny" "$out/field_guided.ply" $discs --guide harmonic
run field_smoothest field "$bunny" "$out/field_smoothest.ply" $discs --method smoothest
run field_lines field "$bunny" "$out/field_lines.ply" --symmetry 2 --guide curvature --guide-weight 1
run polar polar "$bunny" "$out/polar.ply" $discs
run streamlines streamlines "$bunny" "$out/streamlines.obj" $discs --guide harmonic --angles 8 --distances 3
run map map "$bunny" "$sphere" "$out/map.ply" --a-source -0.33,0.296,0.13,0.05 --a-sink -0.26,-0.49,0,0.05 \
    --b-source 0,0,1,0.1 --b-sink 0,0,-1,0.1
run texture texture "$bunny" "$pattern" "$out/texture.ply" $discs --guide harmonic --neighborhood 5
run render render "$out/field.ply" "$out/render.png" --color-by dist --view 30,15 --size 300,300
run render_texture render "$out/texture.ply" "$out/render_texture.png" --size 300,300
run export export "$out/field_guided.ply" "$out/export.ply" --scalar potential --float
hashes=$(cd "$out" && sha256sum $(ls | sort))
if [ "${3:-}" = "--check" ]; then
  if ! diff <(echo "$hashes") "$expected"; then
    echo "output-hashes.sh: the outputs above differ from $expected" >&2
    exit 1
  fi
  echo "output-hashes.sh: all $(echo "$hashes" | wc -l) outputs as in $expected"
else
  echo "$hashes"
fi
