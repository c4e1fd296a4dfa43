"""baselines.allocator: large freed blocks stay in the process (glibc), nothing else changes."""

from __future__ import annotations

import subprocess
import sys

# In a fresh interpreter: after the call, a 64 MB block comes from the heap (no mmap'd block
# counted by mallinfo2), and a second one reuses the first's memory (the heap does not grow).
PROBE = """
import ctypes, ctypes.util
import numpy as np
from baselines.allocator import keep_freed_memory

class MallInfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in (
        "arena", "ordblks", "smblks", "hblks", "hblkhd", "usmblks", "fsmblks", "uordblks",
        "fordblks", "keepcost")]

libc = ctypes.CDLL(ctypes.util.find_library("c"))
libc.mallinfo2.restype = MallInfo2
print(keep_freed_memory(), keep_freed_memory())
block = np.ones(2**23)  # 64 MB
info = libc.mallinfo2()
print(info.hblkhd < 2**26, info.arena >= 2**26)
del block
before = libc.mallinfo2().arena
block = np.ones(2**23)
print(libc.mallinfo2().arena == before)
"""


def test_large_blocks_come_from_the_heap_and_are_reused() -> None:
    out = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out == ["True", "True", "True", "True", "True"]


def test_default_glibc_maps_large_blocks() -> None:
    """The probe can fail: without the call, the same block is mmap'd."""
    probe = PROBE.replace("print(keep_freed_memory(), keep_freed_memory())", "")
    out = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[0] == "False"
