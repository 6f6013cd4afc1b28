"""Sampling and analysis of the three methods (SALib for Sobol' and Morris), on usable rows only.

Unusable rows (failed, not converged, NaN output under ``nan_policy="drop"``) are never given to
SALib. Sobol' drops every Saltelli block (a base row and its 2D+1 derived rows) holding one; SALib
infers N from ``Y.size / (2D + 2)``, so the remaining N' blocks are a consistent, smaller sample.
Morris drops every trajectory (D + 1 rows) holding one.
"""

from __future__ import annotations

import numpy as np

from ..errors import ConfigError
from .problem import BOUNDED, salib_problem, to_unit_quantiles

__all__ = ["DEFAULT_N", "MIN_GROUPS", "analyze", "sample"]

DEFAULT_N = {"sobol": 128, "morris": 20, "oat": 11}
#: fewest usable Saltelli blocks / Morris trajectories an analysis accepts
MIN_GROUPS = {"sobol": 8, "morris": 4}
NUM_LEVELS = 4
#: one-at-a-time curves of an unbounded distribution span these quantiles
OAT_QUANTILES = (0.025, 0.975)


def check_n(method, n):
    if n is None:
        return DEFAULT_N[method]
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ConfigError("n", f"expected an integer, got {n!r}")
    n = int(n)
    if method == "sobol":
        if n < MIN_GROUPS["sobol"] or n & (n - 1):
            lo = 1 << max(n.bit_length() - 1, 3)
            raise ConfigError("n", f"Sobol' needs a power of 2 >= {MIN_GROUPS['sobol']} base samples, got {n} "
                                   f"(use {lo} or {2 * lo})")
    elif n < (MIN_GROUPS["morris"] if method == "morris" else 2):
        what = "trajectories" if method == "morris" else "levels"
        raise ConfigError("n", f"{method} needs at least {MIN_GROUPS.get(method, 2)} {what}, got {n}")
    return n


def sample(method, params, n, seed):
    """Sample matrix (rows × D, SI) and the row-group size (Saltelli block / trajectory / None)."""
    problem = salib_problem(params)
    D = len(params)
    if method == "sobol":
        from SALib.sample import sobol

        return sobol.sample(problem, n, calc_second_order=True, scramble=True, seed=seed), 2 * D + 2
    if method == "morris":
        from SALib.sample import morris

        unb = [p.key for p in params if p.dist not in BOUNDED]
        if unb:
            raise ConfigError(unb[0], "Morris needs a bounded distribution (range, unif, logunif, triang or truncnorm)")
        return morris.sample(problem, n, num_levels=NUM_LEVELS, seed=seed), D + 1
    # one at a time: D blocks of n levels (the others at their nominal) + the nominal config last
    U = np.linspace(0.0, 1.0, n)
    rows = []
    for j, p in enumerate(params):
        u = U if p.dist in BOUNDED else np.linspace(*OAT_QUANTILES, n)
        vals = to_unit_quantiles([p], u[:, None])[:, 0]
        block = np.tile([q.nominal for q in params], (n, 1))
        block[:, j] = vals
        rows.append(block)
    rows.append(np.array([[q.nominal for q in params]]))
    return np.vstack(rows), None


def group_mask(ok, size):
    """Row mask keeping whole groups of ``size`` rows with every row usable."""
    g = ok.reshape(-1, size).all(axis=1)
    return np.repeat(g, size), int(g.sum())


def analyze(method, params, X, Y, ok, *, seed, n, conf_level=0.95, num_resamples=100):
    """Indices as ``{name: (dims, array)}`` and the usable-row mask actually analysed."""
    problem = salib_problem(params)
    D = len(params)
    rng_seed = int(np.random.SeedSequence(seed).generate_state(1)[0]) + 1  # SALib ignores a seed of 0
    if method == "oat":
        return _oat(params, X, Y, ok, n), ok
    size = 2 * D + 2 if method == "sobol" else D + 1
    keep, groups = group_mask(ok, size)
    what = "Saltelli blocks" if method == "sobol" else "Morris trajectories"
    if groups < MIN_GROUPS[method]:
        raise ConfigError("output", f"only {groups} of {len(ok) // size} {what} have a usable output in every row "
                                    f"(need {MIN_GROUPS[method]}); see sample_status, narrow the ranges or use "
                                    f"nan_policy")
    Yk = Y[keep]
    if np.ptp(Yk) == 0:
        raise ConfigError("output", f"is constant ({Yk[0]:.6g}) over the {groups} usable {what}: no sensitivity "
                                    f"to analyse (widen the ranges or choose another output)")
    if method == "sobol":
        from SALib.analyze import sobol

        S = sobol.analyze(problem, Yk, calc_second_order=True, num_resamples=num_resamples,
                          conf_level=conf_level, seed=rng_seed)
        out = {k: ("param", np.asarray(S[k], float)) for k in ("S1", "S1_conf", "ST", "ST_conf")}
        out["S2"] = (("param", "param2"), np.asarray(S["S2"], float))
        out["S2_conf"] = (("param", "param2"), np.asarray(S["S2_conf"], float))
        return out, keep
    from SALib.analyze import morris

    S = morris.analyze(problem, X[keep], Yk, num_resamples=num_resamples, conf_level=conf_level,
                       num_levels=NUM_LEVELS, seed=rng_seed)
    return {k: ("param", np.asarray(S[k], float)) for k in ("mu", "mu_star", "mu_star_conf", "sigma")}, keep


def _oat(params, X, Y, ok, n):
    D = len(params)
    Yu = np.where(ok, Y, np.nan)
    curve = Yu[: D * n].reshape(D, n)
    value = np.stack([X[j * n:(j + 1) * n, j] for j in range(D)])
    with np.errstate(all="ignore"):
        finite = np.isfinite(curve)
        cmax = np.where(finite.any(1), np.nanmax(np.where(finite, curve, -np.inf), axis=1), np.nan)
        cmin = np.where(finite.any(1), np.nanmin(np.where(finite, curve, np.inf), axis=1), np.nan)
    return {
        "curve": (("param", "level"), curve),
        "value": (("param", "level"), value),
        "low_value": ("param", curve[:, 0]),
        "high_value": ("param", curve[:, -1]),
        "curve_min": ("param", cmin),
        "curve_max": ("param", cmax),
        "swing": ("param", cmax - cmin),
        "nominal_value": ((), float(Yu[-1])),
    }
