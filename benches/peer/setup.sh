#!/usr/bin/env bash
# Create (or reuse) a Python venv with numpy + scipy for the peer benchmarks, and sdypy-EMA
# + pyuff for the modal identification peer (correlate_sdypy.py).
# Usage: bash benches/peer/setup.sh [VENV_DIR]   (default /var/tmp/nrev-peer-venv)
# The last line printed is the venv's python path.
set -euo pipefail

VENV_DIR="${1:-/var/tmp/nrev-peer-venv}"

if [ ! -x "$VENV_DIR/bin/python" ]; then
    python3 -m venv "$VENV_DIR" >&2
fi

PY="$VENV_DIR/bin/python"

if ! "$PY" -c 'import numpy, scipy' >/dev/null 2>&1; then
    "$PY" -m pip install --quiet --disable-pip-version-check numpy scipy >&2
fi

if ! "$PY" -c 'import sdypy.EMA, pyuff' >/dev/null 2>&1; then
    "$PY" -m pip install --quiet --disable-pip-version-check sdypy-ema==0.31.0 pyuff >&2
fi

"$PY" -c 'import numpy, scipy; print("numpy", numpy.__version__, "scipy", scipy.__version__)' >&2
echo "$PY"
