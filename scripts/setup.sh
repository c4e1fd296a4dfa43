#!/usr/bin/env bash
# Creates ./.venv with vmpe (editable) and everything its tests, benchmarks and baselines need.
# Safe to re-run. Usage: bash scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install --quiet --upgrade pip
# torch goes in first and pinned: with no torch installed, pip resolves an unpinned torch (asked
# for by stable-baselines3) to a multi-GB CUDA build. On these machines torch==2.13.0 is the CPU
# build kept on local disk; elsewhere, install the CPU build from PyTorch's own index first.
if ! .venv/bin/python -c "import torch" 2>/dev/null; then
    .venv/bin/python -m pip install --quiet "torch==2.13.0"
fi
.venv/bin/python -m pip install --quiet -e ".[test,baselines,bench]"
echo "set-up done: $(.venv/bin/python -c 'import vmpe, torch; print("vmpe", vmpe.__version__, "torch", torch.__version__)')"
