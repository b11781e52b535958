#!/usr/bin/env bash
# Runs the benchmarks (Release build) and writes their JSON lines to build/bench/results.jsonl; the scaling
# benchmark's table goes to build/bench/scaling.tsv and its plot to doc/images/scaling.png (gnuplot). Then
# scripts/results.py writes doc/results.md from those lines (with --quick: build/bench/results.md, and
# without texture's --patterns, --seeds and --repeats runs).
#   scripts/bench.sh [--quick]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/install-deps.sh --bench
bash scripts/build.sh graph_build field polar map texture scaling corpus corpus_fields commands dirfield_cli \
  dirfield_python
mkdir -p build/bench doc/images
: > build/bench/results.jsonl
quick=false
for arg in "$@"; do [ "$arg" = --quick ] && quick=true; done
for b in graph_build field polar map texture commands; do
  build/release/benchmark/$b "$@" | tee -a build/bench/results.jsonl
done
# The Python module against the program, on the same inputs and options.
/usr/bin/python3 benchmark/python_overhead.py --cli build/release/examples/dirfield/dirfield \
  --python build/release/python --data build/data "$@" | tee -a build/bench/results.jsonl
# Texture synthesis with other exemplars, over random seeds, and with exemplars whose windows repeat.
if ! $quick; then
  for mode in --patterns --seeds --repeats; do
    build/release/benchmark/texture $mode | tee -a build/bench/results.jsonl
  done
fi
# Normals on every closed mesh of the demo data, against CGAL's spanning tree, and their speed.
build/release/benchmark/corpus --orientation all | tee -a build/bench/results.jsonl
build/release/benchmark/corpus --speed | tee -a build/bench/results.jsonl
# Harmonically guided fields on every closed genus-0 mesh, from 10 random placements each.
build/release/benchmark/corpus_fields | tee -a build/bench/results.jsonl
build/release/benchmark/scaling "$@" --table build/bench/scaling.tsv | tee -a build/bench/results.jsonl
bash scripts/plot-scaling.sh build/bench/scaling.tsv doc/images/scaling.png
# The document of the figures, from this run's lines.
if $quick; then
  python3 scripts/results.py --output build/bench/results.md
else
  python3 scripts/results.py
fi
