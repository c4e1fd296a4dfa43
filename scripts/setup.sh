#!/usr/bin/env bash
# Creates ./.venv with vmpe (editable) and everything its tests, benchmarks and baselines need,
# at the exact versions of requirements/lock.txt (refresh it with: python scripts/lock.py).
# With --rllib, creates ./.venv-rllib instead, from requirements/lock-rllib.txt: the same plus
# Ray RLlib (the extra rllib), which pins an older gymnasium than the main lock's, so it lives
# in a venv of its own (python -m baselines.train --engine rllib runs there).
# Safe to re-run. Usage: bash scripts/setup.sh [--rllib]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
VENV=.venv
LOCK=requirements/lock.txt
case "${1:-}" in
  "") ;;
  --rllib) VENV=.venv-rllib LOCK=requirements/lock-rllib.txt ;;
  *) echo "usage: bash scripts/setup.sh [--rllib]" >&2; exit 2 ;;
esac
[ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
# The lock pins torch's CPU build (torch==2.13.0+cpu). This project's machines keep it on local
# disk; elsewhere, point pip at PyTorch's CPU index first:
#   PIP_EXTRA_INDEX_URL=https://download.pytorch.org/whl/cpu bash scripts/setup.sh
"$VENV/bin/python" -m pip install --quiet -r "$LOCK"
"$VENV/bin/python" -m pip install --quiet --no-deps -e .
"$VENV/bin/python" -m pip check
echo "set-up of $VENV done: $("$VENV/bin/python" -c 'import vmpe, torch; print("vmpe", vmpe.__version__, "torch", torch.__version__)')"
