"""How the kernels are compiled: with or without numba's reference counting.

Numba keeps every array alive by reference counting (its runtime, NRT): each time an
array is bound to a new variable, which includes every argument of an inlined helper and
every argument of a call, it emits an atomic increment and later a decrement. Where
LLVM cannot pair and remove them (loops with several exits, calls in between), they
stay in the loop. In the event loop that was about 100 atomic operations per impact,
a third of the engine's time (``perf`` on the N = 1000, tau = 1 benchmark).

Kernels that only read and write arrays they are given, and allocate nothing, do not
need the runtime: :data:`no_refcount` compiles them without it (numba's ``_nrt=False``),
so passing arrays and bundles of arrays to helpers costs nothing. A function compiled
this way that tried to allocate an array would fail to compile, loudly. The callers
that allocate (``start_frame``, ``advance_frame``) keep the runtime and own the arrays.
"""

from __future__ import annotations

from numba import njit

#: decorator for non-allocating hot kernels: compiled without reference counting
no_refcount = njit(cache=True, _nrt=False)
