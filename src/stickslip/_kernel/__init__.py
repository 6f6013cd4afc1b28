"""The compiled engine (numba). Private: the public API is in the parent package; a model author's
is :mod:`stickslip.models.api`.

Written once for every model: the event-driven Dormand–Prince integrator, event location, steady-state
detection, linear stability and batch entry points (:mod:`.engine`, a template bound to each model's
kernel by :mod:`.build`), the friction laws (:mod:`.friction`), the status and regime table
(:mod:`.codes`), the layout of the settings and summary vectors (:mod:`.layout`) and the memory of
models with a delay (:mod:`.history`: the stored dense output a delayed state is read from). The
equations of motion are the models' own (:mod:`stickslip.models`), and every run — a single
:func:`stickslip.simulate` or a sweep's points — goes through the same engine.
"""
