"""Numba kernels of the event-driven shearing-box engine.

One physical concern per module:

- :mod:`hill`         closed-form Hill free flight (and velocity kicks in reference form)
- :mod:`boundary`     sheared-periodic geometry: the shear rate, images, shear offset, wrapping
- :mod:`layout`       column indices and names of the raw sums and diagnostics
- :mod:`restitution`  normal coefficient of restitution laws, picked by name
- :mod:`impact`       resolution of one frictionless hard-sphere impact
- :mod:`predict`      contact-time prediction on the exact relative Hill motion
- :mod:`neighbours`   cell grid and per-frame neighbour lists with displacement allowances
- :mod:`heap`         the event queue (4-ary heap, (time, id) slots) and an indexed heap
- :mod:`frame`        frame start (lists, first predictions, queue) and the event loop
- :mod:`sampling`     zone-resolved instantaneous (local) sums at frame ends
- :mod:`jit`          the two ways kernels are compiled: with numba's reference counting
                      (kernels that allocate) or without it (hot loops, ``no_refcount``)
"""

from ringsim._numba_cache import install as _install_cache_lock

_install_cache_lock()  # before any kernel is compiled (see ringsim._numba_cache)
