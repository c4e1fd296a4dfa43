#!/usr/bin/env bash
# Creates ./.venv with vmpe (editable) and everything its tests, benchmarks and baselines need,
# at the exact versions of requirements/lock.txt (refresh it with: python scripts/lock.py).
# Safe to re-run. Usage: bash scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
# The lock pins torch's CPU build (torch==2.13.0+cpu). This project's machines keep it on local
# disk; elsewhere, point pip at PyTorch's CPU index first:
#   PIP_EXTRA_INDEX_URL=https://download.pytorch.org/whl/cpu bash scripts/setup.sh
.venv/bin/python -m pip install --quiet -r requirements/lock.txt
.venv/bin/python -m pip install --quiet --no-deps -e .
.venv/bin/python -m pip check
echo "set-up done: $(.venv/bin/python -c 'import vmpe, torch; print("vmpe", vmpe.__version__, "torch", torch.__version__)')"
