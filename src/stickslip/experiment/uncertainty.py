"""Uncertainty of an output-error fit (:mod:`.oefit`): covariance, profile check, bootstrap.

* :func:`_covariance` — ``cov = s² (JᵀJ)⁻¹`` with each residual weighted by ``1/√τ``
  (:func:`_row_weights`, τ the correlation time of its signal's residuals: serially correlated
  samples are not independent), ``s² = max(1, χ²/dof)``; keys without effect are unbounded.
* :func:`_profile_effect` — does halving or doubling a key alone raise χ² by more than the 95 %
  χ²₁ quantile? A key that changes nothing does not.
* :func:`bootstrap` — parametric bootstrap: refits on records resimulated from the fitted model
  through the measurement chain.
"""

from __future__ import annotations

import math

import numpy as np

from .cycles import measured_cycles

__all__ = ["bootstrap"]

PROFILE_STEP = math.log(2.0)
CHI2_95 = 3.841458820694124


def _profile_effect(prob, x, rows, s2):
    """Per parameter: does a factor-2 change either way (the others held) raise the cost by more
    than the 95 % χ²₁ quantile (3.84 s²)? A key the data do not see fails (not identifiable)."""
    base = float(np.sum((prob.residual(x) * rows) ** 2))
    out = []
    for i in range(x.size):
        rises = []
        for step in (-PROFILE_STEP, PROFILE_STEP):
            xi = x.copy()
            xi[i] += step
            rises.append(float(np.sum((prob.residual(xi) * rows) ** 2)) - base)
        out.append(min(rises) > CHI2_95 * s2)
    return out


def _row_weights(prob, r):
    """``1/√τ`` per residual, τ the correlation time of its window's signal (see
    :func:`~.cycles.correlation_time`): the covariance counts independent samples only."""
    from .cycles import correlation_time, residual_layout

    out, off = [], 0
    for mc in prob.cycles:
        lab = residual_layout(mc)
        seg = r[off:off + lab.size]
        w = np.ones(lab.size)
        for j in range(len(mc.signals)):
            sel = lab == j
            w[sel] = 1.0 / math.sqrt(correlation_time(seg[sel]))
        out += [w, np.ones(len(prob.features))]
        off += lab.size + len(prob.features)
    return np.concatenate(out)


def _covariance(J, chi2, m, n):
    dof = m - n
    s2 = max(1.0, chi2 / dof) if dof > 0 else 1.0
    _u, s, vt = np.linalg.svd(J, full_matrices=False)
    tiny = s <= (s.max() if s.size else 0.0) * 1e-8
    inv = np.where(tiny, np.inf, 1.0 / np.where(tiny, 1.0, s) ** 2)
    with np.errstate(invalid="ignore"):
        cov = (vt.T * np.where(np.isinf(inv), 0.0, inv)) @ vt * s2
    sd = np.sqrt(np.abs(np.diag(cov)))
    # a key the data do not see (no effect), or the main part of a direction they do not see, is
    # unbounded
    norms = np.linalg.norm(J, axis=0)
    sd[norms <= norms.max() * 1e-8] = np.inf
    for i in np.flatnonzero(tiny):
        sd[np.abs(vt[i]) > 0.5] = np.inf
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    return sd, corr, s2


def bootstrap(result, n=20, *, seed=0, max_nfev=40) -> dict:
    """Parametric bootstrap: refit ``n`` times on records resimulated from the fitted model.

    Each replicate simulates every window with the fitted values at its operating point and passes
    it through the measurement chain of :func:`~.synthetic.synthesize` — encoder quantisation at
    the record's resolution with a random encoder zero, Gaussian speed and torque noise of the σ
    estimated from the record —,
    finds the breakaways again and refits from the estimate. So the spread includes what the noise
    does to the breakaway times and the counts, not only white noise on the samples.

    Returns (and stores in ``result.bootstrap``) ``{"n", "samples": {key: array}, "interval":
    {key: (lo, hi)}, "percentile", "bias", "std"}``: ``interval`` is the basic (reverse-percentile)
    95 % interval — the refits' 2.5–97.5 % offsets from the estimate, reflected about it, so a bias
    of the method (the refits' mean offset, ``bias``) is taken out —; ``percentile`` the plain one.
    """
    import copy

    from .oefit import _solve

    prob, diff_step = result._problem
    x_hat = np.array([math.log(result.fitted[k] / prob.p0[k]) for k in prob.shared]
                     + [math.log(result.local[k][w] / prob.p0[k][w]) for w in range(len(prob.cycles))
                        for k in prob.local])
    draws = []
    for b in range(int(n)):
        p = copy.copy(prob)
        p.cycles = [_resimulated(prob, x_hat, w, result.measured[w], seed * 1000 + b * 10 + w)
                    for w in range(len(prob.cycles))]
        p.sizes = [sum(v.size for s in mc.signals for v in mc.values[s]) + mc.n_cycles for mc in p.cycles]
        res, _ = _solve(p, x_hat, max_nfev, diff_step)
        draws.append(res.x[: len(prob.shared)])
    draws = np.array(draws)
    samples = {k: prob.p0[k] * np.exp(draws[:, i]) for i, k in enumerate(prob.shared)}
    interval, bias = {}, {}
    for i, k in enumerate(prob.shared):
        lo, hi = np.percentile(draws[:, i], [2.5, 97.5])
        xk = x_hat[i]
        # basic (reverse-percentile) interval: the refits' offset from the estimate, the other way
        interval[k] = (prob.p0[k] * math.exp(2 * xk - hi), prob.p0[k] * math.exp(2 * xk - lo))
        bias[k] = float(result.fitted[k] * (math.exp(float(np.mean(draws[:, i])) - xk) - 1.0))
    out = {"n": int(n), "samples": samples, "interval": interval, "bias": bias,
           "percentile": {k: (float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5))) for k, v in samples.items()},
           "std": {k: float(np.std(v, ddof=1)) for k, v in samples.items()}}
    result.bootstrap = out
    return out


def _resimulated(prob, x, w, ds, seed):
    """Window ``w`` resimulated with parameters ``x`` and measured again (see :func:`bootstrap`)."""
    from ..simulate import simulate
    from .cycles import noise_sigma
    from .metrics import _valid_values, _window_mask
    from .synthetic import synthesize

    mc = prob.cycles[w]
    t0, t1 = mc.window
    cfg = prob.base[w].replace(prob.changes(x, w))
    settle = prob.settle
    sim = simulate(cfg.replace({"simulation.duration": settle + (t1 - t0) + 0.01}))
    sim = sim.assign_coords(time=sim["time"].values - settle + t0)
    t = np.asarray(ds["time"].values, float)
    sel = _window_mask(t, mc.window)
    noise = {}
    for name, arg in (("bit_speed", "speed_noise"), ("bit_torque", "torque_noise")):
        noise[arg] = float(noise_sigma(_valid_values(ds, name)[sel])) if name in ds else 0.0
    cpr = next((ds[a].attrs.get("counts_per_rev") for a in ("bit_angle", "top_angle") if a in ds), None)
    if cpr:  # the encoders' zero is arbitrary: a random phase per replicate decorrelates the counts
        rng = np.random.default_rng(seed)
        q = 2 * math.pi / float(cpr)
        sim = sim.assign({a: sim[a] + rng.uniform(0.0, q) for a in ("bit_angle", "top_angle") if a in sim})
    fs = float(ds.attrs.get("sample_rate") or 1.0 / np.median(np.diff(t)))
    syn = synthesize(sim, sample_rate=fs, counts_per_rev=int(cpr) if cpr else None, wob=mc.wob if
                     math.isfinite(mc.wob) else None, seed=seed, **noise)
    return measured_cycles(syn, mc.window, mc.signals, stick_tolerance=mc.tolerance, **prob.opts)
