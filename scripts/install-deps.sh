#!/usr/bin/env bash
# Installs the Debian packages dirfield builds with (nothing is vendored or downloaded from elsewhere).
# As root it runs apt-get; otherwise it prints the command and stops.
#   scripts/install-deps.sh [--bench | --fuzz | --docs]
#     --bench: also gnuplot and GNU time, for scripts/bench.sh's plot and peak memory; --fuzz: clang and
#     its libFuzzer runtime, for scripts/fuzz.sh; --docs: doxygen, for scripts/docs.sh
set -euo pipefail
packages=(build-essential cmake libcgal-dev libeigen3-dev libboost-graph-dev libtbb-dev catch2 libbenchmark-dev
          libpng-dev ccache python3-meshio pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib)
case "${1:-}" in
  --bench) packages+=(gnuplot-nox time) ;;
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;
  --docs) packages+=(doxygen) ;;
  "") ;;
  *) echo "install-deps.sh: unknown option '$1' (--bench, --fuzz or --docs)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps.sh: all ${#packages[@]} packages are installed"
  exit 0
fi
command=(apt-get install -y --no-install-recommends "${missing[@]}")
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: missing packages; as root run: ${command[*]}" >&2
  exit 1
fi
# Refresh the package lists only when they are missing or a day old.
if [ -z "$(find /var/lib/apt/lists -maxdepth 1 -name '*Packages*' -mtime -1 2>/dev/null | head -1)" ]; then
  apt-get update -q
fi
DEBIAN_FRONTEND=noninteractive "${command[@]}"
