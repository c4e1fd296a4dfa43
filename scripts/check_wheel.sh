#!/usr/bin/env bash
# Builds the wheel and the sdist, installs the wheel with no extras into a fresh venv, and runs
# the README's "Use" block there (minus its vector_env line, which needs the baselines extra),
# outside the repository so that only the installed package can be imported.
# Usage: bash scripts/check_wheel.sh   (needs network access to PyPI for build and the deps)
set -euo pipefail
cd "$(dirname "$0")/.."
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 -m venv "$work/build-venv"
"$work/build-venv/bin/python" -m pip install --quiet build
"$work/build-venv/bin/python" -m build --outdir "$work/dist" .
ls "$work/dist"
python3 -m venv "$work/user-venv"
"$work/user-venv/bin/python" -m pip install --quiet "$work"/dist/vmpe-*.whl
"$work/user-venv/bin/python" - README.md > "$work/use.py" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
block = re.search(r"```python\n(.*?)```", text[text.index("## Use"):], re.S).group(1)
print("\n".join(line for line in block.splitlines() if "vmpe.vector_env" not in line))
EOF
(cd "$work" && "$work/user-venv/bin/python" use.py)
echo "wheel check passed: the README's Use block runs on the wheel with no extras"
