"""Numba kernels of the event-driven shearing-box engine.

One physical concern per module:

- :mod:`hill`         closed-form Hill free flight (and velocity kicks in reference form)
- :mod:`boundary`     sheared-periodic geometry: images, shear offset, wrapping
- :mod:`restitution`  normal coefficient of restitution laws, picked by name
- :mod:`impact`       resolution of one frictionless hard-sphere impact
- :mod:`predict`      contact-time prediction on the exact relative Hill motion
- :mod:`neighbours`   cell grid and per-frame neighbour lists with displacement allowances
- :mod:`heap`         indexed binary min-heap of per-particle next events
- :mod:`frame`        the event loop over one frame
- :mod:`sampling`     zone-resolved instantaneous (local) sums at frame ends
"""
