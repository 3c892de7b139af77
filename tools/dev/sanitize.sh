#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (gcc), in
# build-asan/, then run by ctest. Not part of CI (it takes about 25 minutes on 2 cores:
# the build most of it); the closing notes give its last result.
#   tools/dev/sanitize.sh [ctest arguments, e.g. -L io]
# Leak detection is off: Mesa's llvmpipe and VTK keep allocations until exit (and
# vtkXMLImageDataReader leaks ~1 KB on some malformed files, see tools/dev/fuzz.sh). Any
# address error or undefined behaviour stops the test that hit it (halt_on_error).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/setup.sh
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-asan
bash tools/fetch_data.sh >/dev/null
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan -j2 --output-on-failure --timeout 900 "$@"
