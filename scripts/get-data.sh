#!/usr/bin/env bash
# Puts the real test data in one folder (default build/data, or $DIRFIELD_DATA_DIR), from Debian packages:
# CGAL's demo data (libcgal-demo). Nothing is downloaded from elsewhere and nothing is committed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dest=${DIRFIELD_DATA_DIR:-$root/build/data}
cgal_data=/usr/share/doc/libcgal-dev/data.tar.gz
files=(meshes/bunny00.off meshes/hand.off meshes/ChineseDragon-10kv.off meshes/armadillo.off meshes/sphere.off
       points_3/sphere_20k_normal.xyz points_3/kitten.xyz points_3/oni.pwn)

if [ ! -f "$cgal_data" ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "get-data.sh: CGAL's demo data is missing; as root run: apt-get install -y --no-install-recommends libcgal-demo" >&2
    exit 1
  fi
  apt-get install -y --no-install-recommends libcgal-demo >/dev/null
fi

missing=()
for f in "${files[@]}"; do [ -s "$dest/$f" ] || missing+=("data/$f"); done
if [ ${#missing[@]} -gt 0 ]; then
  mkdir -p "$dest"
  tar -xzf "$cgal_data" -C "$dest" --strip-components=1 "${missing[@]}"
fi
echo "data in $dest: ${#files[@]} files"
