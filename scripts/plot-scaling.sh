#!/usr/bin/env bash
# Plots benchmark/scaling's table (rows "input points stage seconds") as seconds against points, log-log,
# one line per stage over the sphere inputs.
#   scripts/plot-scaling.sh TABLE OUT.png
set -euo pipefail
table=$1
out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
stages=""
for stage in graph normal_estimation wavefront relaxation multiresolution multiresolution_5 exact polar pipeline; do
  awk -v s="$stage" '$1 == "sphere" && $3 == s { print $2, $4 }' "$table" > "$tmp/$stage.dat"
  [ -s "$tmp/$stage.dat" ] && stages="$stages $stage"
done
plots=""
for stage in $stages; do
  plots="$plots${plots:+, }'$tmp/$stage.dat' using 1:2 with linespoints linewidth 2 title '${stage//_/ }'"
done
gnuplot <<GNUPLOT
set terminal pngcairo size 900,600 noenhanced
set output '$out'
set logscale xy
set grid
set key left top
set xlabel 'points (uniform unit-sphere samples, default radius)'
set ylabel 'seconds (2 threads)'
set title 'dirfield stages against the number of points'
plot $plots
GNUPLOT
echo "plot-scaling.sh: wrote $out"
