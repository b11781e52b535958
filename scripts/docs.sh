#!/usr/bin/env bash
# Builds the API reference with Doxygen (doc/Doxyfile) into build/doc/html. Every warning is an error: an
# undocumented public name or a broken link in doc/manual.md fails the build. First, the manual's code
# samples must be the ones examples/manual_samples.cpp compiles (scripts/check-samples.sh); after, no public
# declaration may name an internal type (scripts/check-public-api.py, on Doxygen's XML).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/check-samples.sh
bash scripts/install-deps.sh --docs
doxygen doc/Doxyfile
python3 scripts/check-public-api.py build/doc/xml
echo "docs.sh: the API reference is in build/doc/html/index.html"
