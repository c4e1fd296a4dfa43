"""Shared test set-up: pygame must find SDL's dummy drivers (no display, no sound card)."""

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
