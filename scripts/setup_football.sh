#!/usr/bin/env bash
# Creates or updates a venv (default ./.venv-football) for the GFootball adapter (football/):
# requirements/lock-football.txt (the main lock plus the `football` extra: gym and the other
# Python packages gfootball needs at run time), vmpe editable, and Google Research Football
# 2.10.2.
#
# - apt: the SDL2/Boost/GL libraries gfootball builds and runs against (only missing ones are
#   installed; as root, or through sudo).
# - gfootball has no wheel on PyPI: its sdist builds a C++ engine (about 13 min on 2 cores).
#   The wheel built once is cached under ${XDG_CACHE_HOME:-~/.cache}/vmpe/wheels, so a second
#   set-up, in any venv of the same Python, installs it in seconds.
# - gfootball is not in the extra: it declares pygame and opencv-python, which clash with the
#   main lock's pygame-ce and opencv-python-headless (same import names). It is installed with
#   --no-deps on top of the lock; pygame-ce and the headless OpenCV serve it. pip check below
#   allows exactly those two unmet declarations.
# - Its own venv, not .venv: scripts/setup.sh's pip check would fail on those declarations, and
#   gym (old OpenAI gym, which gfootball imports) stays out of the main venv.
#
# Safe to re-run. Usage: bash scripts/setup_football.sh [VENV]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON="${PYTHON:-python3}"
VENV="${1:-.venv-football}"
GFOOTBALL_VERSION=2.10.2
# The wheel build runs `python3 -c 'import psutil'` (in the lock) and needs wheel.
BUILD_PINS=(wheel==0.48.0)
APT_PACKAGES=(
  libsdl2-dev libsdl2-image-dev libsdl2-ttf-dev libsdl2-gfx-dev
  libboost-python-dev libboost-thread-dev libboost-system-dev libboost-filesystem-dev
  cmake build-essential libgl1-mesa-dev libegl-dev xvfb xauth
)
CACHE="${XDG_CACHE_HOME:-$HOME/.cache}/vmpe/wheels"

missing=()
for pkg in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$pkg")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "apt-get install ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

[ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
PY="$VENV/bin/python"
"$PY" -m pip install --quiet -r requirements/lock-football.txt "${BUILD_PINS[@]}"
"$PY" -m pip install --quiet --no-deps -e .

tag="$("$PY" -c 'import sys; print(f"cp{sys.version_info[0]}{sys.version_info[1]}")')"
wheel="$(ls "$CACHE"/gfootball-"$GFOOTBALL_VERSION"-"$tag"-*.whl 2>/dev/null | head -n 1 || true)"
if [ -z "$wheel" ]; then
  echo "building gfootball $GFOOTBALL_VERSION from its sdist (about 13 min on 2 cores) ..."
  mkdir -p "$CACHE"
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  PATH="$(cd "$VENV/bin" && pwd):$PATH" "$PY" -m pip wheel --quiet --no-build-isolation \
    --no-deps "gfootball==$GFOOTBALL_VERSION" -w "$tmp"
  built="$(ls "$tmp"/gfootball-*.whl)"
  mv "$built" "$CACHE/"
  wheel="$CACHE/$(basename "$built")"
  echo "cached $wheel"
fi
"$PY" -m pip install --quiet --no-deps "$wheel"

# gfootball's declared pygame and opencv-python are served by pygame-ce and
# opencv-python-headless (see above); any other unmet requirement fails the set-up.
problems="$("$PY" -m pip check 2>&1 | grep -vE '^gfootball [0-9.]+ requires (pygame|opencv-python), which is not installed\.$' | grep -v '^No broken requirements found\.$' || true)"
if [ -n "$problems" ]; then
  echo "$problems" >&2
  exit 1
fi
SDL_VIDEODRIVER=dummy "$PY" -c 'import gfootball_engine, football; print("set-up of '"$VENV"' done: gfootball", football.GFOOTBALL_VERSION)'
