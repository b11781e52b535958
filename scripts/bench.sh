#!/usr/bin/env bash
# Runs the benchmarks (Release build) and writes their JSON lines to build/bench/results.jsonl.
#   scripts/bench.sh [--quick]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/build.sh graph_build field polar map texture
mkdir -p build/bench
: > build/bench/results.jsonl
for b in graph_build field polar map texture; do
  build/release/benchmark/$b "$@" | tee -a build/bench/results.jsonl
done
