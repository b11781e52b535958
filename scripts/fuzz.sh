#!/usr/bin/env bash
# Fuzzes what dirfield reads from outside (point files, exemplar images, --directions files, the command
# line) with libFuzzer, AddressSanitizer and UBSan, for a fixed time:
#   scripts/fuzz.sh [SECONDS]     default 600; exits non-zero on the first crash (its input is in build/fuzz)
# The corpus grows in build/fuzz/corpus, from seeds written here (the selector byte, then a valid input).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-600}
bash scripts/install-deps.sh --fuzz
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${DIRFIELD_JOBS:-2}" --target fuzz_inputs

corpus=build/fuzz/corpus
mkdir -p "$corpus"
# Selector bytes (see test/fuzz/fuzz_inputs.cpp): 0 PLY, 1 OFF, 2 XYZ, 3 PWN, 4 PNG, 5 GIMP pattern,
# 6 --directions file, 7 a command line (first byte: the command; words separated by NUL).
printf '\000ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n' > "$corpus/seed_ply"
printf '\000ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n\000\000\200\077\000\000\000\000\000\000\000\000' > "$corpus/seed_ply_binary"
printf '\001OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n' > "$corpus/seed_off"
printf '\0020 0 0\n1 0 0 0 0 1\n0 1 0\n' > "$corpus/seed_xyz"
printf '\0030 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n' > "$corpus/seed_pwn"
printf '\004\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52\x00\x00\x00\x02\x00\x00\x00\x02\x08\x02\x00\x00\x00\xfd\xd4\x9a\x73\x00\x00\x00\x11\x49\x44\x41\x54\x78\x9c\x63\xf8\xcf\xc0\x00\x44\x60\xe2\x3f\x03\x00\x1d\xf0\x03\xfd\xa0\x33\x09\x89\x00\x00\x00\x00\x49\x45\x4e\x44\xae\x42\x60\x82' > "$corpus/seed_png"
printf '\005\000\000\000\030\000\000\000\001\000\000\000\002\000\000\000\001\000\000\000\003GPAT\377\000\000\000\377\000' > "$corpus/seed_pat"
printf '\0060 1 0 0\n5 0 1 0 free\n# a comment\n' > "$corpus/seed_directions"
printf '\007\002in.xyz\000out.ply\000--source\0000,0,1,0.1,1,0,0\000--sink\0000,0,-1,0.1\000--symmetry\0002\000--method\000smoothest' > "$corpus/seed_field"
printf '\007\004a.xyz\000b.xyz\000out.ply\000--a-source\0001,2,3,0.5\000--b-sink\0000,0,0,1\000--step\0000.01\000--integrator=rk4' > "$corpus/seed_map"

cd build/fuzz
# The whole log is in build/fuzz/fuzz.log; a crash's input is written to build/fuzz (crash-*, leak-*, ...).
./test/fuzz/fuzz_inputs corpus -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 -max_len=4096 \
  -print_final_stats=1 > fuzz.log 2>&1 || { tail -60 fuzz.log; echo "fuzz.sh: a crash; see build/fuzz/fuzz.log" >&2; exit 1; }
tail -8 fuzz.log
echo "fuzz.sh: no crash in $seconds s"
