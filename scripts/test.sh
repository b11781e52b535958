#!/usr/bin/env bash
# The whole test suite, from a fresh clone: dependencies, data, Release build, ctest, the suite again under
# ASan and UBSan (without TBB), the API reference, and a consumer project built against the installed
# package. CI runs exactly this (.ci/run).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=${DIRFIELD_JOBS:-2}

bash scripts/build.sh
ctest --preset release -j "$jobs"

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer, built without TBB: memory errors,
# undefined behaviour and the sequential build (no TBB) in one run.
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$jobs" --target dirfield_tests dirfield_cli
ctest --preset asan -j "$jobs"

# The API reference builds without a warning.
bash scripts/docs.sh >/dev/null

# find_package(dirfield) from another project, against the installed tree.
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install build/release --prefix "$prefix/install" >/dev/null
cmake -S test/consumer -B "$prefix/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix/install" >/dev/null
cmake --build "$prefix/consumer" -j "$jobs" >/dev/null
"$prefix/consumer/consumer"
"$prefix/install/bin/dirfield" --help >/dev/null
echo "test.sh: all tests passed"
