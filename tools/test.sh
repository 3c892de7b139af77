#!/usr/bin/env bash
# The README's second command (and what .ci/run calls): install, build, fetch the real
# data (so its tests run rather than skip), and run the whole test suite with ctest.
#   tools/test.sh [ctest arguments, e.g. -L unit]
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/build.sh
if ! bash tools/fetch_data.sh; then
  if [ "${CI:-}" = "true" ]; then echo "tools/test.sh: fetching the real data failed" >&2; exit 1; fi
  echo "tools/test.sh: could not fetch the real CT/MRI; their tests will be skipped" >&2
fi
# The Python tests' packages (numpy, nibabel, SimpleITK, pytest from PyPI) in build/python-venv.
if ! bash tools/python_env.sh; then
  if [ "${CI:-}" = "true" ]; then echo "tools/test.sh: the Python test environment failed" >&2; exit 1; fi
  echo "tools/test.sh: no Python test environment; the Python tests will be skipped" >&2
fi
ctest --preset release -j "$(nproc)" "$@"
