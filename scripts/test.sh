#!/usr/bin/env bash
# The whole test suite, from a fresh clone: dependencies, data, Release build, ctest, and a consumer
# project built against the installed package. CI runs exactly this (.ci/run).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=${DIRFIELD_JOBS:-2}

bash scripts/build.sh
ctest --preset release -j "$jobs"

# The build still works without TBB (everything sequential): the suite again, without it.
cmake --preset no-tbb >/dev/null
cmake --build --preset no-tbb -j "$jobs" --target dirfield_tests dirfield_cli
ctest --preset no-tbb -j "$jobs"

# find_package(dirfield) from another project, against the installed tree.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/release --prefix "$prefix/install" >/dev/null
cmake -S test/consumer -B "$prefix/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/install" >/dev/null
cmake --build "$prefix/consumer" -j "$jobs" >/dev/null
"$prefix/consumer/consumer"
"$prefix/install/bin/dirfield" --help >/dev/null
echo "test.sh: all tests passed"
