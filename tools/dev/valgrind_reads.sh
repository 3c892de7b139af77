#!/usr/bin/env bash
# Memcheck over volray's readers: `volray info` of every volume file in the repository and
# the fetched data (each format), then the adversarial suite's crafted files (its
# DeclaredSizes and MemorySafety classes) with the program run under valgrind. Any invalid
# read or write, or use of an uninitialised value, fails (exit status 99). Leaks are not
# checked (VTK and Mesa keep allocations until exit). Needs build/ (tools/build.sh) and
# valgrind; about 10 minutes on 2 cores. Not part of CI; its last result is in the notes.
#   tools/dev/valgrind_reads.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v valgrind >/dev/null || { apt-get update -q && apt-get install -y -q valgrind; }
vg=(valgrind -q --error-exitcode=99 --leak-check=no --track-origins=yes)
failed=0 count=0
while IFS= read -r file; do
  count=$((count + 1))
  if ! out=$("${vg[@]}" build/volray info "$file" 2>&1 >/dev/null); then
    echo "FAILED: volray info $file"; echo "$out" | head -40; failed=$((failed + 1))
  else
    echo "clean: $file"
  fi
done < <(find data tests/golden -type f \( -name '*.vti' -o -name '*.nii' -o -name '*.nii.gz' \
           -o -name '*.mha' -o -name '*.mhd' -o -name '*.nrrd' -o -name '*.vtk' \) | sort)
echo "valgrind: $count volume files read, $failed with errors"
VOLRAY_WRAPPER="${vg[*]}" ctest --test-dir build -j2 --timeout 300 \
  -R "DeclaredSizes|MemorySafety" --output-on-failure | tail -5
[ "$failed" -eq 0 ]
