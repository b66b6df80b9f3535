"""Keep freed memory in the process: the allocator setting of the commands that evaluate many designs.

No equations. One evaluation makes a few thousand temporary NumPy arrays, many of them larger than
glibc's mmap threshold (128 KiB at first): by default each is mapped from the kernel when made and
unmapped when freed, so every evaluation faults its ~10 MB of temporaries in again, page by page
(about 2400 page faults on the example). On this project's machines that cost 10-15 % of an
evaluation in the main thread and up to half of it in a worker thread (the web server's and Dask's):
59 against 109 ms median on the example in a thread pool (benchmarks/bench_evaluate.py
``--compare-allocator`` times the two settings in turn). :func:`retain_freed_memory` raises the mmap threshold and the trim threshold, so
freed temporaries stay in the heap and the next evaluation reuses them; the process keeps its peak
heap (tens of MB) instead of returning it between evaluations.

It changes no result, only where the allocator takes memory from. Elsewhere than glibc (macOS,
Windows, musl) it does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

#: glibc's mallopt parameters (malloc.h) and the values set: blocks up to 32 MiB (glibc's largest
#: fixed threshold on 64-bit) come from the heap, and up to 256 MiB of free heap is kept.
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3
MMAP_THRESHOLD_BYTES = 32 * 1024 * 1024
TRIM_THRESHOLD_BYTES = 256 * 1024 * 1024


@functools.cache
def retain_freed_memory() -> bool:
    """Make glibc keep freed blocks for reuse (see the module doc); True where it was set.

    Called by every command once its options are parsed (cli.main), by the web application and its
    sensitivity worker, and by each sweep batch (a Dask worker of any cluster); later calls in the
    same process do nothing.
    """
    name = ctypes.util.find_library("c")
    if not name:
        return False
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes, mallopt.restype = (ctypes.c_int, ctypes.c_int), ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)) and bool(mallopt(_M_TRIM_THRESHOLD,
                                                                                    TRIM_THRESHOLD_BYTES))
