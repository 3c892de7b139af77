#!/usr/bin/env bash
# ctest's python.module: pytest in build/python-venv (tools/python_env.sh) on the module the
# build made (BUILD/python). 77 = skipped: no environment, outside CI.
#   run_pytest.sh BUILD_DIR TESTS_DIR
set -uo pipefail
build=$1 tests=$2
py=$build/python-venv/bin/python
if [ ! -x "$py" ] || ! "$py" -c "import numpy, pytest" 2>/dev/null; then
  echo "python tests: no build/python-venv (run tools/python_env.sh)" >&2
  [ "${CI:-}" = "true" ] && exit 1
  exit 77
fi
PYTHONPATH="$build/python" exec "$py" -m pytest -q -s -p no:cacheprovider "$tests"
