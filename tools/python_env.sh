#!/usr/bin/env bash
# The Python tests' environment: a virtual environment at build/python-venv of the
# interpreter the build made the module for (CMake's Python_EXECUTABLE), with numpy,
# nibabel, SimpleITK and pytest from PyPI. Idempotent; tools/test.sh calls it.
set -euo pipefail
cd "$(dirname "$0")/.."
python=$(sed -n 's/^_\?Python_EXECUTABLE:[A-Z]*=//p' build/CMakeCache.txt 2>/dev/null | head -1 || true)
if [ -z "$python" ]; then
  echo "tools/python_env.sh: no Python module in this build (pybind11 or headers missing)" >&2
  exit 1
fi
venv=build/python-venv
[ -x $venv/bin/python ] || "$python" -m venv $venv
if ! $venv/bin/python -c "import numpy, nibabel, SimpleITK, pytest" 2>/dev/null; then
  $venv/bin/python -m pip install -q --disable-pip-version-check \
    "numpy>=1.24" "nibabel>=5" "SimpleITK>=2.2" "pytest>=7"
fi
