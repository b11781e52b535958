#!/usr/bin/env bash
# Puts the real test data in one folder (default build/data, or $DIRFIELD_DATA_DIR), from Debian packages:
# all of CGAL's demo meshes (libcgal-demo's data/meshes, the corpus benchmark/corpus scans) and a few of its
# point sets, and GIMP's texture patterns (gimp-data), copied to patterns/. Nothing is downloaded from
# elsewhere and nothing is committed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dest=${DIRFIELD_DATA_DIR:-$root/build/data}
cgal_data=/usr/share/doc/libcgal-dev/data.tar.gz
files=(points_3/sphere_20k_normal.xyz points_3/kitten.xyz points_3/oni.pwn)
marker=meshes/.complete  # written once the whole meshes folder is unpacked

if [ ! -f "$cgal_data" ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "get-data.sh: CGAL's demo data is missing; as root run: apt-get install -y --no-install-recommends libcgal-demo" >&2
    exit 1
  fi
  apt-get install -y --no-install-recommends libcgal-demo >/dev/null
fi

missing=()
for f in "${files[@]}"; do [ -s "$dest/$f" ] || missing+=("data/$f"); done
[ -f "$dest/$marker" ] || missing+=(data/meshes)
if [ ${#missing[@]} -gt 0 ]; then
  mkdir -p "$dest"
  tar -xzf "$cgal_data" -C "$dest" --strip-components=1 "${missing[@]}"
  touch "$dest/$marker"
fi
meshes=$(find "$dest/meshes" -type f ! -name .complete | wc -l)
gimp_patterns=/usr/share/gimp/2.0/patterns
patterns=(Animal/leopard Wood/pine Wood/wood1 Wood/bark Stone/brick Fabric/burlap Plant/leaves Legacy/Stripes2px Wood/walnut Stone/stone33)
if [ ! -d "$gimp_patterns" ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "get-data.sh: GIMP's patterns are missing; as root run: apt-get install -y --no-install-recommends gimp-data" >&2
    exit 1
  fi
  apt-get install -y --no-install-recommends gimp-data >/dev/null
fi
mkdir -p "$dest/patterns"
for p in "${patterns[@]}"; do cp -u "$gimp_patterns/$p.pat" "$dest/patterns/"; done
echo "data in $dest: $meshes meshes, ${#files[@]} point sets, ${#patterns[@]} patterns"
