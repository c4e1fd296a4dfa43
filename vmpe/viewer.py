"""A pygame window for ``render_mode="human"``; pygame is imported only when one opens."""

from __future__ import annotations

import numpy as np


class Viewer:
    """Shows RGB frames scaled up to ``window_size`` pixels on the longer side."""

    def __init__(self, title: str, window_size: int = 512) -> None:
        try:
            import pygame
        except ImportError as err:  # pragma: no cover - depends on the install
            raise ImportError(
                'render_mode="human" needs pygame: pip install "vmpe[human]"'
            ) from err
        self._pygame = pygame
        self._title = title
        self._window_size = window_size
        self._screen = None
        self._clock = pygame.time.Clock()

    def show(self, frame: np.ndarray, fps: int) -> None:
        """Draw one ``(H, W, 3)`` frame and keep the window responsive."""
        pygame = self._pygame
        height, width = frame.shape[:2]
        scale = self._window_size / max(height, width)
        size = (round(width * scale), round(height * scale))
        if self._screen is None:
            pygame.init()
            pygame.display.set_caption(self._title)
            self._screen = pygame.display.set_mode(size)
        surface = pygame.surfarray.make_surface(np.ascontiguousarray(frame.transpose(1, 0, 2)))
        self._screen.blit(pygame.transform.scale(surface, size), (0, 0))
        pygame.event.pump()
        pygame.display.flip()
        self._clock.tick(fps)

    def close(self) -> None:
        """Close the window (safe to call more than once)."""
        if self._screen is not None:
            self._pygame.display.quit()
            self._screen = None
