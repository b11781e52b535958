#!/usr/bin/env bash
# The whole test suite, from a fresh clone: dependencies, data, Release build, ctest, and a consumer
# project built against the installed package. CI runs exactly this (.ci/run).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=${DIRFIELD_JOBS:-2}

bash scripts/install-deps.sh
bash scripts/get-data.sh

cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"

# find_package(dirfield) from another project, against the installed tree.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/release --prefix "$prefix/install" >/dev/null
cmake -S test/consumer -B "$prefix/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/install" >/dev/null
cmake --build "$prefix/consumer" -j "$jobs" >/dev/null
"$prefix/consumer/consumer"
"$prefix/install/bin/dirfield" --help >/dev/null
echo "test.sh: all tests passed"
