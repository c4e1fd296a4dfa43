"""Keep freed memory in the process: glibc's allocator settings for PPO's update.

A PPO update allocates and frees the same large tensors in every minibatch (a None+CNN
minibatch of 600 images of 4 x 84 x 84 floats is 68 MB, and each op on it makes another).
glibc serves every block over 32 MB by ``mmap`` and unmaps it when freed, and gives the
heap's free top back to the system past a trim threshold, so each new tensor pays page faults
again on first touch: about 30 ms per 68 MB here, a third of the CNN update. With ``mmap`` off
and no trimming, freed blocks are reused as they are, as jemalloc or tcmalloc (PyTorch's tuning
guide) would. The computation is unchanged, bit for bit. Measured: None+CNN and
Segmentation+CNN train about 1.3x faster, the tracklet baselines use about 5 % less CPU
(docs/benchmarks.md).

Memory freed in a run is then not given back to the system until the process ends, so a
process's peak resident memory is what it keeps.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import platform

# mallopt parameters of glibc's malloc.h.
M_TRIM_THRESHOLD = -1
M_MMAP_MAX = -4
# The largest value mallopt takes (an int): the heap is never trimmed.
NEVER = 2**31 - 1


def keep_freed_memory() -> bool:
    """Turn off glibc's ``mmap`` for large blocks and its heap trimming in this process.

    Returns ``True`` when both settings took, ``False`` where the C library is not glibc
    (macOS, musl: nothing is changed there). Safe to call more than once; it affects
    allocations made after the call.
    """
    if platform.system() != "Linux" or platform.libc_ver()[0] != "glibc":
        return False
    libc = ctypes.CDLL(ctypes.util.find_library("c"))
    return bool(libc.mallopt(M_MMAP_MAX, 0)) and bool(libc.mallopt(M_TRIM_THRESHOLD, NEVER))
