"""The model interface: what a model declares, and the contract its compiled kernel meets.

A model is one module. On the Python side it declares a :class:`Model` (its config schema, how a
config becomes a parameter record, how a record becomes the kernel's parameter vector, and how a
run's states and outputs become dataset variables). On the compiled side the same module defines,
as module-level numba functions and integer constants, the kernel below. :mod:`stickslip._kernel.build`
binds them into one copy of the engine (integrator, event location, steady-state detection,
linear stability, output), which is written once for every model.

Kernel contract
---------------
Constants (int):

``NS``
    Number of states. ``y`` is a float64 array of ``NS`` entries, SI.
``NOUT``
    Number of outputs recorded at each output time (see ``outputs``).
``BIT_ANGLE``, ``BIT_SPEED``
    Indices of the bit angle (rad; cyclic: excluded from every periodicity and stationarity test,
    reset to 0 between continuation steps) and of the bit speed (rad/s; the stick/slip variable).

Functions (``@njit``; ``P`` the point's parameter vector, ``tw, tT`` the batch's friction table,
``mode`` the bit's mode: ``STUCK`` = 0, ``+1`` / ``-1`` slipping forwards / backwards):

``rhs(P, tw, tT, mode, y, D, j)``
    Write ``dy/dt`` into row ``j`` of ``D``. The system is autonomous. In mode ``STUCK`` the bit
    speed is 0 and must stay 0: ``D[j, BIT_SPEED] = D[j, BIT_ANGLE] = 0``. While slipping in
    direction ``s`` the bit's friction torque is ``s · T_dyn(|Ω|)``. It must not allocate (the
    integrator's inner loop is compiled without reference counting); declare it
    ``@njit(cache=True, inline="always")``, and the small functions it calls too: the engine
    calls it from the integrator's stages (inlined there) and through one wrapper everywhere else.
``stuck_torque(P, tw, tT, y) -> float``
    The torque the bit must hold to stay stuck at state ``y`` (N·m), signed: stuck while
    ``|stuck_torque| ≤ static_torque``, breaking away in its direction when it exceeds it.
``static_torque(P) -> float``
    The static friction limit (N·m).
``outputs(P, tw, tT, mode, y, O, io)``
    Write the ``NOUT`` outputs (e.g. torques) at state ``y`` into row ``io`` of ``O``.
``scales(P, tw, tT, w_nom, sc) -> float``
    Write a positive absolute scale of each state into ``sc`` (the error control's floor and the
    unit of the periodicity and stationarity tolerances) and return the slowest time scale τ (s).
    ``w_nom`` is the steady rotation speed (rad/s; 0 where there is none).
``speed_range(P, tw, tT) -> (lo, hi)``, ``speed_balance(P, tw, tT, w) -> float``
    The equilibrium equations reduced to the bit speed: steady rotation is at the fastest root of
    ``speed_balance`` in ``[lo, hi]`` (the net torque at steady speed ``w``); ``lo == hi`` means the
    speed is imposed and equals ``lo``.
``fill_steady(P, tw, tT, w, y)``
    Write the state of steady rotation at bit speed ``w`` into ``y`` (the engine then refines it
    by Newton on ``rhs`` and takes its stability from the Jacobian's eigenvalues).
``impose(P, y)``
    Write the values the parameters impose on the state (e.g. a top speed in speed control) into
    ``y``; called on the rest state and on every continuation start.
``dynamic_states(P, idx) -> n``
    Write into ``idx`` the indices of the ``n`` states that carry dynamics in slip (not the bit
    angle, nor a state held constant): the unknowns of the equilibrium and of its Jacobian.

Optional: ``NORM_STATES`` (int, default ``NS``), the count the error norm's mean square is divided
by (a model that grows states with zero derivative keeps its runs unchanged), and
``KERNEL_DEPENDENCIES`` (a tuple of modules whose compiled functions the kernel calls, e.g.
:mod:`stickslip.models.top_drive`: part of the compiled engine's cache key), and
``slip_curvature(P, tw, tT, mode, ye, sc) -> (L, r)``: for a model whose only nonlinearity in
slip is the bit's friction (in the bit speed's equation, a function of the bit speed alone), a bound
``|g| ≤ L z²`` on that equation's departure from its linearisation at the equilibrium ``ye``, in
scale units (``z = δΩ / sc[BIT_SPEED]``, ``g`` the departure divided by ``sc[BIT_SPEED]``), valid
while ``|z| ≤ r`` and the bit slips on in ``mode``; ``(inf, 0)`` where there is none. With it the
engine certifies a basin of stable steady rotation (a Lyapunov level set) and goes to the
equilibrium as soon as a run enters it; without it (the default), only within 1e-3 of the scales.

Models whose state count depends on the config
-----------------------------------------------
``NS`` is a compile-time constant of the engine. A model whose state count follows from its
parameters (e.g. the number of elements of a discretised string) declares ``kernel`` as a
callable ``kernel(record) -> module`` instead of a module: it returns a small kernel module for the
record's size that defines the constants (``NS``, ``NOUT``, ``BIT_ANGLE``, ``BIT_SPEED``) and binds
the model's compiled functions, which read the size from ``P`` at run time. Such a module has no
source file: it carries its identity in ``__kernel_source__`` (the text the engine's cache key is
hashed from; it must change whenever the functions or the constants change). One engine is compiled
(and cached by numba) per distinct size. :meth:`Model.engine_for` picks it for a record.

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
steady state, the summary — is the engine's.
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
