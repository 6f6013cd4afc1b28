"""The model interface: what a model declares, and the contract its compiled kernel meets.

A model is one module. On the Python side it declares a :class:`Model` (its config schema, how a
config becomes a parameter record, how a record becomes the kernel's parameter vector, and how a
run's states and outputs become dataset variables). On the compiled side the same module defines,
as module-level numba functions and integer constants, the kernel below. :mod:`stickslip._kernel.build`
binds them into one copy of the engine (integrator, event location, steady-state detection,
linear stability, output), which is written once for every model.

Kernel contract
---------------
In the style of scipy's ``OdeSolver``: what the engine needs of a model, and when it calls it.
``P`` is the point's parameter vector, ``tw, tT`` the batch's friction table, ``M`` the contacts'
modes (int64[NC], see *Contacts*), ``H`` the engine's memory (float64[:, :]; empty, shape (0, 0),
for a model that keeps none), ``t`` the time (s; the system is autonomous unless it reads ``H``),
``y`` the state (float64[NS], SI), ``c`` a contact's index.

Constants (int, or tuples of int):

``NS``
    Number of states.
``NOUT``
    Number of outputs recorded at each output time (see ``outputs``).
``CYCLIC``
    Index of the cyclic state (e.g. the bit angle, rad): excluded from every periodicity and
    stationarity test, reset to 0 between continuation steps; its rate over a cycle is the mean
    speed. ``-1`` if the model has none (the mean speed is then NaN).
``CONTACT_KIND``, ``CONTACT_VAR``
    The contacts, one entry each (``NC = len(CONTACT_KIND) ≥ 1``): the kind, ``FRICTION`` or ``GAP``
    (:mod:`stickslip._kernel.codes`), and the switching variable, a state index (for a ``GAP``
    contact, whose switching function is ``gap``, any index, e.g. ``-1``). Contact 0 is the
    *observed* contact, a ``FRICTION`` one: its variable is the speed the engine's summaries
    describe (the Poincaré section at its maxima, its extremes, the stick fraction, the breakaways).

Contacts
~~~~~~~~
A contact is in one of its modes; the engine locates every switch exactly (a root of the
mode's switching function on the step's dense output, then a step of exactly that length), so no
step straddles one. Contacts whose switches fall at the same instant (within 1e-12 of the step)
switch together, in their order, each by its law with the modes of those before it already
updated. An accumulation of switches (32 within 1e-6 of the slowest time scale: Zeno) stops the
run with the status ``failed: Zeno (switches accumulate)``.

``FRICTION`` — a set-valued friction law on a speed ``v = y[CONTACT_VAR[c]]``. Modes:

* ``+1`` / ``-1``, slipping forwards / backwards: ``rhs`` applies the sliding force of its
  direction. The mode holds while ``s·v ≥ 0``; where ``v`` reaches 0 the law decides.
* ``STUCK`` (0): ``v ≡ 0`` (the engine sets it to 0; ``rhs`` must write ``D[j, v] = 0``, and 0 for the
  cyclic state's rate if it is the contact's angle). The contact holds ``hold(...)``, the force or
  torque that keeps it stuck, and stays stuck while that lies in ``limits(P, c) = (lo, hi)``; it
  breaks away towards the side the hold leaves them.

The law at a stop: stuck if ``lo ≤ hold ≤ hi`` (``hold`` evaluated with ``M[c] = STUCK``), else
slipping on towards the side it exceeds. At a breakaway: slipping towards the exceeded side, unless
the hold no longer moves out (a graze of the limit within rounding: it stays stuck).

``GAP`` — a unilateral contact on a gap function ``g = gap(...)`` (e.g. a depth of cut). Modes
``IN_CONTACT`` (+1) while ``g ≥ 0`` and ``LIFTED`` (−1) while ``g ≤ 0``; at ``g = 0`` the mode flips (the
contact is made or lost). ``rhs`` applies the forces of the mode (e.g. no cutting while lifted); the
engine constrains no state.

Functions (``@njit``):

``rhs(P, tw, tT, M, H, t, y, D, j)``
    Write ``dy/dt`` into row ``j`` of ``D`` in the modes ``M`` (see *Contacts*). It must not allocate
    (the integrator's inner loop is compiled without reference counting); declare it
    ``@njit(cache=True, inline="always")``, and the small functions it calls too: the engine calls
    it from the integrator's stages (inlined there) and through one wrapper everywhere else.
``hold(P, tw, tT, M, H, t, y, c) -> float``
    What friction contact ``c`` must hold to stay stuck at state ``y`` (N or N·m, signed), ``M[c]``
    being ``STUCK`` and the other contacts in their modes. ``inline="always"``.
``limits(P, c) -> (lo, hi)``
    The stuck interval of friction contact ``c`` (``lo < hi``; Coulomb: ``(-T_s, T_s)``).
    ``inline="always"``.
``gap(P, tw, tT, M, H, t, y, c) -> float`` (only with ``GAP`` contacts)
    The gap of contact ``c``: ≥ 0 in contact, < 0 lifted (SI). ``inline="always"``.
``outputs(P, tw, tT, M, H, t, y, O, io)``
    Write the ``NOUT`` outputs (e.g. torques) at state ``y`` into row ``io`` of ``O``.
``scales(P, tw, tT, w_nom, sc) -> float``
    Write a positive absolute scale of each state into ``sc`` (the error control's floor and the
    unit of the periodicity and stationarity tolerances) and return the slowest time scale τ (s).
    ``w_nom`` is the steady speed of contact 0 (rad/s; 0 where there is none).
``speed_range(P, tw, tT) -> (lo, hi)``, ``speed_balance(P, tw, tT, w) -> float``
    The equilibrium equations reduced to contact 0's speed: steady rotation is at the fastest root
    of ``speed_balance`` in ``[lo, hi]`` (the net torque at steady speed ``w``); ``lo == hi`` means the
    speed is imposed and equals ``lo``.
``fill_steady(P, tw, tT, w, y)``
    Write the state of steady rotation at speed ``w`` into ``y`` (the engine then refines it by
    Newton on ``rhs`` and takes its stability from the Jacobian's eigenvalues).
``impose(P, y)``
    Write the values the parameters impose on the state (e.g. a top speed in speed control) into
    ``y``; called on the rest state and on every continuation start.
``dynamic_states(P, idx) -> n``
    Write into ``idx`` the indices of the ``n`` states that carry dynamics in slip (not the cyclic
    state, nor a state held constant): the unknowns of the equilibrium and of its Jacobian.

The equilibrium and stability analyses (Newton, Jacobian, the stuck-for-good proof) call ``rhs``
and ``hold`` with an empty memory and ``t = 0``. The stuck-for-good proof (a Lyapunov bound on the
stuck dynamics) is made only for a model with one contact.

Memory (delay equations)
~~~~~~~~~~~~~~~~~~~~~~~~
A model whose ``rhs`` reads its own past declares a memory; the engine then keeps the dense output
(the DP5 interpolant) of every accepted step and passes it as ``H`` (:mod:`stickslip._kernel.history`).
Before every call of ``rhs``, ``hold``, ``gap``, ``outputs`` and ``after_switch`` it writes the
*delayed state* ``z = y(s)`` into row 0, so the model reads ``H[0, i]`` and nothing else of ``H``:

``NHIST`` (int, default 0)
    ``NS`` to keep a history (0: none — the engine then compiles no memory code at all, so the
    models without one pay nothing: every memory branch is behind a compile-time ``NHIST > 0``).
``LAG_STATE`` (int, default -1), ``lag_value(P) -> float``
    The delay: ``-1`` for a constant one, ``s = t − lag_value(P)``; else a state that never
    decreases (a bit angle), and ``s`` the latest past time at which it was ``y[LAG_STATE] −
    lag_value(P)`` (a drag bit's blade one blade angle back: a state-dependent delay).
``prehistory(P, y, PRE)``
    The history before t = 0, a straight line through the initial state ``y``: ``PRE[0, i]`` its
    value at s = 0, ``PRE[1, i]`` its slope (steady drilling, a bit at rest, a constant).

The breaking points — t = 0, every switch, and each instant the delayed argument reaches one (up to
order 5) — are located as events, so no step straddles one; a step is at most half the current lag.
The steady-state detectors (sections, Newton, the Jacobian's eigenvalues, stuck for good) are not
compiled for such a model: its steady state is a history, its stability the characteristic roots of
the linearised delay equation (:mod:`stickslip.stability`). The run goes to its end, logs every
switch in ``H`` and the model classifies it (:mod:`stickslip.models.delay_base`).

Optional, for any model: ``active(P, M, c) -> bool`` (default True): whether contact ``c`` switches
in the modes ``M`` of the others (the wear flats while the bit is lifted do not);
``after_switch(P, tw, tT, M, H, t, y, c)`` (default: nothing), called after contact ``c`` switched
(every contact at that instant in order): it may set other contacts' modes or a state exactly (a
touch-down sets the wear flats' mode, and ``d_n = 0``); ``ABSOLUTE_ERROR`` (int, default 0): 1 to
measure every state's local error against its scale alone, not relative to its value (states
that grow without bound: positions, angles).

Optional: ``NORM_STATES`` (int, default ``NS``), the count the error norm's mean square is divided
by (a model that grows states with zero derivative keeps its runs unchanged), and
``KERNEL_DEPENDENCIES`` (a tuple of modules whose compiled functions the kernel calls, e.g.
:mod:`stickslip.models.top_drive`: part of the compiled engine's cache key), and
``slip_curvature(P, tw, tT, M, ye, sc) -> (L, r)``: for a model whose only nonlinearity in
slip is contact 0's friction (in its speed's equation, a function of that speed alone), a bound
``|g| ≤ L z²`` on that equation's departure from its linearisation at the equilibrium ``ye``, in
scale units (``z = δΩ / sc[v]``, ``g`` the departure divided by ``sc[v]``), valid while ``|z| ≤ r``
and contact 0 slips on in its mode; ``(inf, 0)`` where there is none. With it the engine certifies
a basin of stable steady rotation (a Lyapunov level set) and goes to the equilibrium as soon as a
run enters it; without it (the default), only within 1e-3 of the scales.

Models whose state count depends on the config
-----------------------------------------------
``NS`` is a compile-time constant of the engine. A model whose state count follows from its
parameters (e.g. the number of elements of a discretised string) declares ``kernel`` as a
callable ``kernel(record) -> module`` instead of a module: it returns the variant of its module for
the record's size, compiled from the same source with ``NS`` (and what follows from it) replaced —
``specialise`` below; the multi-section string compiles one per element count. One engine is
compiled (and cached by numba) per distinct size. :meth:`Model.engine_for` picks it for a record.

Variants compiled from one source
---------------------------------
A model whose *compiled code* should differ with the config (e.g. a top drive that needs no
controller states: :mod:`stickslip.models.top_drive`) writes its kernel once, in terms of module
constants, and its ``kernel(record)`` returns
``stickslip._kernel.build.specialise(module, tag, {"NAME": value, ...})``: a copy of the module's
compiled part (its text up to the ``# ---…--- declaration`` line) with those constants replaced,
imported from a generated file so that numba compiles and caches it on its own, and branches on
the constants fold away. The drill string compiles four variants this way (speed, torque, PI and
full top drive: 4, 4, 5 and 9 states).

Everything else — the Dormand–Prince steps, locating the events, switching modes, recognising the
steady state, the summary — is the engine's. A model module names its own states (the drill string's
``BIT_SPEED``, say); the engine knows them only through this contract.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import ModuleType
from typing import Callable

__all__ = ["Model", "Variable"]


@dataclass(frozen=True)
class Variable:
    """A named quantity: units (pint-readable, SI) and a long name."""

    name: str
    units: str
    long_name: str


@dataclass(frozen=True)
class Model:
    """What a model declares (Python side).

    name : str
        ``model = "NAME"`` in a config.
    kernel : module or callable
        The module holding the compiled kernel (contract above); usually the model's own module. Or
        ``kernel(record) -> module`` when the state count depends on the parameters (see above).
    schema : dict
        ``{section: {key: dimension}}`` of the config keys the model reads (dimensions as in
        :mod:`stickslip.units`; ``"choice"`` with ``choices``, ``"list:DIM"`` for lists).
    build : callable
        ``build(config) -> record``: the frozen, validated parameter record. Written with numpy
        arithmetic and :func:`stickslip.params.check`, so that it also evaluates arrays of points
        at once (the sweep engine passes swept keys as arrays).
    pack : callable
        ``pack(record, n) -> (P, tw, tT)``: the parameter vectors of ``n`` points, shape (n, NP),
        and the friction table.
    states, outputs : tuple of Variable
        The kernel's states (in order) and outputs (in order).
    variables : callable
        ``variables(record, Y, O) -> {name: array}`` from the states ``Y`` (n, NS) and outputs
        ``O`` (n, NOUT) of a run: the dataset variables (each named in ``dataset_variables``).
    dataset_variables : tuple of Variable
        Units and long names of the variables ``variables`` returns.
    attrs : callable
        ``attrs(record) -> dict``: the derived parameters written as run attributes.
    choices, defaults : dict
        Allowed values of ``choice`` keys, and documented defaults (SI) of optional keys.
    lists : tuple of str
        Sections given as arrays of tables (``[[section]]`` in TOML, any number, in order). Their keys
        read ``"section[i].key"`` (i from 0), and errors name them so.
    coords : callable
        ``coords(record) -> {dim: (values, units, long_name)}``: coordinates of the extra dimensions
        of dataset variables (e.g. ``depth`` along a string). A variable returned by ``variables``
        with shape (n, m) has dimensions ``("time", dim)`` for the one ``dim`` of length m.

    Optional capabilities (each analysis asks the model for what it needs; none names a model):

    speed_key : str
        The config key of the drive's set point swept by critical-speed searches
        (``sensitivity`` output ``critical_rpm``), e.g. ``"top_drive.speed"``; ``""``: none.
    variant_keys : tuple of str
        The choice keys that select the model's variant (``("top_drive.mode", "friction.law")``),
        named in messages that depend on them (a swept key that changes nothing).
    natural_frequencies : callable or None
        ``natural_frequencies(record, top, bit, n) -> ndarray`` (Hz, ascending): the string's lowest
        ``n`` linear torsional modes, ``top`` ``"fixed"``/``"free"``/``"drive"`` (already resolved
        from the drive's mode), ``bit`` ``"free"``/``"fixed"`` (:func:`stickslip.natural_frequencies`).
    top_drive_view : callable or None
        ``top_drive_view(config) -> dict``: the model's top drive as :mod:`stickslip.control`
        analyses it (its packed block, inertia, damping, impedance and held-top modes).
    with_normal_force : callable or None
        ``with_normal_force(record, series) -> record``: the record driven by a measured normal
        force (``simulate(..., normal_force=...)``, :mod:`stickslip.models.normal_force`).
    torque_scale : (float, str)
        The factor and unit label torques are plotted in (``(1e-3, "kN·m")`` for a drill string).
    plot_labels : dict
        Plot labels of dataset variables that differ from the drill string's
        (``{"surface_torque": "motor torque kT·i"}``).
    """

    name: str
    kernel: ModuleType
    schema: dict
    build: Callable
    pack: Callable
    states: tuple
    outputs: tuple
    variables: Callable
    dataset_variables: tuple
    attrs: Callable = lambda record: {}
    choices: dict = field(default_factory=dict)
    defaults: dict = field(default_factory=dict)
    lists: tuple = ()
    coords: Callable = lambda record: {}
    speed_key: str = ""
    variant_keys: tuple = ("friction.law",)
    natural_frequencies: Callable | None = None
    top_drive_view: Callable | None = None
    with_normal_force: Callable | None = None
    torque_scale: tuple = (1.0, "N·m")
    plot_labels: dict = field(default_factory=dict)

    @property
    def engine(self):
        """The compiled engine bound to this model's kernel (a model of fixed state count)."""
        from .._kernel.build import engine

        if not isinstance(self.kernel, ModuleType):
            raise TypeError(f"model {self.name!r}: the state count depends on the parameters; use engine_for(record)")
        return engine(self.kernel)

    def engine_for(self, record):
        """The compiled engine for a parameter record (its size, for a parameter-dependent kernel)."""
        from .._kernel.build import engine

        return engine(self.kernel if isinstance(self.kernel, ModuleType) else self.kernel(record))
