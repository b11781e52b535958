#!/usr/bin/env bash
# Checks that every C++ block of the manual (doc/manual.md) is one of the samples that
# examples/manual_samples.cpp compiles and runs (between its `//! [name]` markers), line for line with the
# indentation ignored, so that no sample in the manual can go stale. scripts/docs.sh runs it.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
awk '
  function strip(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }
  FNR == NR {  # the samples file: each marked sample as one string of stripped lines
    if ($0 ~ /^[ \t]*\/\/! \[/) { if (inside) { samples[++n] = text; inside = 0 } else { inside = 1; text = "" }; next }
    if (inside) text = text strip($0) "\n"
    next
  }
  /^```cpp/ { block = ""; in_block = 1; start = FNR; next }
  /^```/ && in_block {
    in_block = 0; found = 0
    for (i = 1; i <= n; ++i) if (samples[i] == block) found = 1
    if (!found) { printf "check-samples.sh: doc/manual.md line %d: this C++ block is not a sample of examples/manual_samples.cpp\n", start; bad = 1 }
    ++blocks; next
  }
  in_block { block = block strip($0) "\n" }
  END { if (bad) exit 1; printf "check-samples.sh: %d C++ blocks of the manual, all among the %d compiled samples\n", blocks, n }
' "$root/examples/manual_samples.cpp" "$root/doc/manual.md"
