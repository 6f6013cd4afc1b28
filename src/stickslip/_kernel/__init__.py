"""Compiled physics and integrator (numba). Private: the public API is in the parent package.

One source of truth: the friction laws (:mod:`.friction`), the equations of motion of both models
(:mod:`.models`) and the event-driven Dormand–Prince integrator (:mod:`.integrate`) are written once
here and called both by :func:`stickslip.simulate` and by the batch sweep engine (:mod:`.batch`).
"""
