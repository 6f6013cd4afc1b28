"""Status, regime and mode codes: one table each (code, name, message), decoded in one place.

The kernel writes the codes; :func:`status_name` and :func:`regime_name` turn them into the strings
of results (``status`` and ``regime`` variables, ``steady_*`` attributes).
"""

import math

import numpy as np

# kinds of contact (stickslip.models.base)
FRICTION = 0  # a set-valued friction law on a speed: slipping ±, or stuck within its limits
GAP = 1  # a unilateral contact on a gap function: in contact (gap ≥ 0) or lifted

# modes of a contact
STUCK = 0  # friction: the speed held at zero
SLIP_POS = 1  # friction: slipping forwards
SLIP_NEG = -1  # friction: slipping backwards
IN_CONTACT = 1  # gap: in contact
LIFTED = -1  # gap: lifted
AUTO = 99  # let the kernel decide from the initial state

# ---- status of a run: (code, name, message)
ST_CONVERGED = 0
ST_NOT_CONVERGED = 1
ST_FAIL_STEP = 2
ST_FAIL_STEPS = 3
ST_FAIL_NONFINITE = 4
ST_RUNAWAY = 5
ST_NO_EQUILIBRIUM = 6
ST_ZENO = 7
ST_FAIL_HISTORY = 8
STATUS = (
    (ST_CONVERGED, "converged", "the steady state was reached and verified"),
    (ST_NOT_CONVERGED, "not converged", "no steady state recognised within the simulated time"),
    (ST_FAIL_STEP, "failed: step size underflow", "the step size fell below rounding"),
    (ST_FAIL_STEPS, "failed: too many steps", "the step budget was exhausted"),
    (ST_FAIL_NONFINITE, "failed: non-finite state", "the state became NaN or infinite"),
    (ST_RUNAWAY, "not converged: runaway",
     "the bit speed grows without bound: no stable steady state at this operating point"),
    (ST_NO_EQUILIBRIUM, "failed: simulation.initial: 'equilibrium' asked for, but no steady rotation exists at this operating point",
     "an equilibrium start was asked for where there is none"),
    (ST_ZENO, "failed: Zeno (switches accumulate)",
     "the contacts' switches accumulate at an instant (infinitely many in finite time): the run stops there"),
    (ST_FAIL_HISTORY, "failed: the delay reached further back than the history holds",
     "a model with memory looked up a past older than the engine's stored history"),
)

# ---- status of a flow to a section (the engine's ``flow``, FL_STATUS)
FL_REACHED = 0  # the section (or the final time) was reached
FL_FAILED = 1  # the integration failed (step size, step budget, non-finite state)
FL_NO_RETURN = 2  # no return to the section before the final time
FL_ZENO = 3  # the switches accumulate

# ---- regime of the steady state
RG_STEADY = 0
RG_STICK_SLIP = 1
RG_STUCK = 2
RG_OSCILLATING = 3
RG_UNKNOWN = 4
REGIME = (
    (RG_STEADY, "steady", "constant rotation at a stable equilibrium"),
    (RG_STICK_SLIP, "stick-slip", "a limit cycle that stops (or reverses) the bit"),
    (RG_STUCK, "stuck", "the bit does not turn"),
    (RG_OSCILLATING, "oscillating", "a slip limit cycle whose amplitude stays above tolerance"),
    (RG_UNKNOWN, "unknown", "not determined (failed, unstable or unfinished)"),
)

STATUSES = tuple(s[1] for s in STATUS)
REGIMES = tuple(r[1] for r in REGIME)


def status_name(code) -> str:
    return STATUSES[int(code)] if math.isfinite(code) else "not converged"


def regime_name(code) -> str:
    return REGIMES[int(code)] if math.isfinite(code) else "unknown"


FAILED = "failed"  # the prefix of every failure status ("failed: <reason>")


def is_failed(name):
    """True where a status (a string, or an array of them) is a failure."""
    if isinstance(name, str):
        return name.startswith(FAILED)
    return np.char.startswith(np.asarray(name).astype(str), FAILED)


def failure_reason(name):
    """The reason of a failure status ("failed: <reason>" → "<reason>"; "" where not failed)."""
    if isinstance(name, str):
        return (name[len(FAILED) + 2:] or name) if name.startswith(FAILED) else ""
    st = np.asarray(name).astype(str)
    out = np.full(st.shape, "", dtype=object)
    bad = is_failed(st)
    out[bad] = [failure_reason(str(x)) for x in st[bad]]  # (only the failed rows: a sweep's are few)
    return out.astype(str)


def is_converged(name):
    """True where a status (a string, or an array of them) is ``converged``."""
    if isinstance(name, str):
        return name == "converged"
    return np.asarray(name).astype(str) == "converged"


def decode(R, errors=None) -> dict:
    """The one decoding of engine summaries ``R`` (shape (..., NR); the R layout of
    :mod:`stickslip._kernel.engine`) into named arrays of the same leading shape.

    ``status`` and ``regime`` (str; ``errors``, a per-row list of None or "failed: <reason>", overrides
    the status where given), ``failed`` (bool), ``reason`` (the failure's reason, "" elsewhere), and
    the metrics — NaN where the row failed, ``period`` only for stick-slip: ``bit_speed_max``,
    ``bit_speed_min``, ``bit_speed_mean``, ``stick_fraction``, ``time_to_steady``, ``period``;
    ``n_steps`` (0 where unknown), ``t_end``.
    """
    from . import layout as L

    R = np.asarray(R, dtype=float)
    st = R[..., L.R_STATUS]
    rg = R[..., L.R_REGIME]
    st_code = np.where(np.isfinite(st), st, ST_NOT_CONVERGED).astype(np.int64)
    rg_code = np.where(np.isfinite(rg), rg, RG_UNKNOWN).astype(np.int64)
    status = np.asarray(STATUSES, dtype=object)[st_code]
    regime = np.asarray(REGIMES, dtype=object)[rg_code]
    if errors is not None:
        err = np.array([e is not None for e in errors], dtype=bool).reshape(status.shape)
        if err.any():
            status[err] = [e for e in errors if e is not None]
    status = status.astype(str)
    failed = is_failed(status)
    regime[failed] = REGIMES[RG_UNKNOWN]
    regime = regime.astype(str)
    keep = ~failed
    out = {"status": status, "regime": regime, "failed": failed, "reason": failure_reason(status)}
    for k, col in (("bit_speed_max", L.R_MAX), ("bit_speed_min", L.R_MIN), ("bit_speed_mean", L.R_MEAN),
                   ("stick_fraction", L.R_STICK), ("time_to_steady", L.R_TSTEADY), ("period", L.R_PERIOD)):
        out[k] = np.where(keep, R[..., col], np.nan)
    out["period"] = np.where(regime == REGIMES[RG_STICK_SLIP], out["period"], np.nan)
    ns = R[..., L.R_NSTEPS]
    out["n_steps"] = np.where(np.isfinite(ns), ns, 0).astype(np.int64)
    out["t_end"] = R[..., L.R_T].copy()
    return out
