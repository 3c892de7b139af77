#!/usr/bin/env bash
# Builds the volume-reader fuzz target with clang's libFuzzer and AddressSanitizer (in
# build-fuzz/) and runs it for the given seconds (default 300) from a seed corpus of small
# valid files. Findings land in build-fuzz/findings/. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-300}
command -v clang++ >/dev/null || { apt-get update -qq && apt-get install -y -qq clang >/dev/null; }
bash tools/setup.sh
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DVOLRAY_BUILD_TESTS=OFF -DVOLRAY_FUZZ=ON >/dev/null
cmake --build build-fuzz --target volray_fuzz_volume_reader
python3 tests/fuzz/make_seeds.py build-fuzz/corpus
mkdir -p build-fuzz/findings
# 2 GiB of memory, as a user's machine would refuse: volray must refuse first. Leak
# detection is off: vtkXMLImageDataReader leaks ~1 KB of array iterators on some malformed
# files (found here; VTK's, not volray's), which would stop every run.
ASAN_OPTIONS=detect_leaks=0 VOLRAY_MAX_VOLUME_MB=512 ./build-fuzz/volray_fuzz_volume_reader build-fuzz/corpus \
  -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -detect_leaks=0 \
  -artifact_prefix=build-fuzz/findings/ -print_final_stats=1
