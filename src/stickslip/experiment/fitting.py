"""Least squares in log-parameters, shared by both identifications (:func:`~.identify.identify`,
on cycle features, and :func:`~.oefit.identify_output`, on the signals).

A fitted key's value is ``v = v₀ · exp(x)`` (``x`` its log-parameter: values stay positive, and
steps are relative). A residual entry the model cannot produce (no stick-slip, a failed run) is
:data:`PENALTY` σ. The Jacobian is taken by differences of a fixed step in ``x`` (the sampled
residual is rough on finer scales: breakaways fall between samples). The covariance of ``x̂`` is
read off the SVD of ``J`` with one cut-off, :data:`SVD_CUTOFF`: singular values below that share
of the largest are directions the data do not see.

* :func:`white_covariance` — ``σ² (JᵀJ)⁻¹``, independent residuals (the features);
* :func:`sandwich_covariance` — ``A⁺ S A⁺``, ``S`` the Newey–West (HAC) covariance of ``Jᵀr`` over
  each signal's serially correlated residuals (:func:`_meat`: the encoder quantisation shared
  through a stick phase, model error); keys without effect are unbounded;
* :func:`profile_effect` — does halving or doubling a key alone raise χ² by more than the 95 %
  χ²₁ quantile (times its variance ratio)? A key that changes nothing does not.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["PENALTY", "SVD_CUTOFF", "Z95", "forward_jacobian", "central_jacobian", "white_covariance",
           "sandwich_covariance", "profile_effect"]

#: residual (in σ) of an entry the simulation does not produce (e.g. no stick-slip)
PENALTY = 1e3
#: singular values of J (and column norms) at or below this share of the largest: not seen by the data
SVD_CUTOFF = 1e-8
#: two-sided 95 % quantiles: the normal's, and χ²₁'s
Z95 = 1.959963984540054
CHI2_95 = 3.841458820694124
PROFILE_STEP = math.log(2.0)
#: Newey–West bandwidth (:func:`_bandwidth`): twice the first lag where a signal's residual
#: autocorrelation falls below HAC_RHO, at most MAX_LAG samples
HAC_RHO = 0.05
MAX_LAG = 400


def forward_jacobian(residual, x, step, r):
    """Forward differences of ``residual`` at ``x`` (where it is ``r``), a fixed step in each log-parameter."""
    out = np.empty((r.size, x.size))
    for j in range(x.size):
        xj = x.copy()
        xj[j] += step
        out[:, j] = (residual(xj) - r) / step
    return out


def central_jacobian(residual, x, step, bound):
    """Central differences of ``residual`` at ``x``, a fixed step in each log-parameter, within
    ``±(bound + 2 step)`` (one-sided there)."""
    from scipy.optimize._numdiff import approx_derivative

    lo = np.full(x.size, -bound - 2 * step)
    return approx_derivative(residual, x, method="3-point", abs_step=step, bounds=(lo, -lo))


def _svd(J):
    """``(s, vt, tiny)``: the singular values and right vectors of ``J``, and which are below the cut-off."""
    _u, s, vt = np.linalg.svd(J, full_matrices=False)
    return s, vt, s <= (s.max() if s.size else 0.0) * SVD_CUTOFF


def white_covariance(J, scale=1.0):
    """``scale · (JᵀJ)⁻¹`` (independent residuals of unit σ, inflated by ``scale``, e.g. χ²/dof);
    all ∞ when a direction is not seen (a singular value below the cut-off)."""
    s, vt, tiny = _svd(J)
    if tiny.any():
        return np.full((J.shape[1],) * 2, np.inf)
    return ((vt.T * (1.0 / s**2)) @ vt) * scale


def profile_effect(residual, x, s2):
    """Per parameter: does a factor-2 change either way (the others held) raise the cost by more
    than the 95 % χ²₁ quantile times that key's variance ratio ``s2`` (3.84 s²ᵢ,
    :func:`sandwich_covariance`: the one-key sandwich variance over the white-noise one)? A key the
    data do not see fails."""
    base = float(np.sum(residual(x) ** 2))
    out = []
    for i in range(x.size):
        rises = []
        for step in (-PROFILE_STEP, PROFILE_STEP):
            xi = x.copy()
            xi[i] += step
            rises.append(float(np.sum(residual(xi) ** 2)) - base)
        out.append(bool(np.isfinite(s2[i])) and min(rises) > CHI2_95 * s2[i])
    return out


def _bandwidth(stretches, r) -> int:
    """The HAC bandwidth of a signal: twice the lag where the residuals' pooled autocorrelation
    first falls below 0.05 (:data:`HAC_RHO`), at most :data:`MAX_LAG` and the stretches' length."""
    longest = max(s.size for s in stretches)
    top = min(MAX_LAG, longest - 1)
    if top < 1:
        return 0
    acf = np.zeros(top + 1)
    for s in stretches:
        v = r[s]
        for k in range(min(top, v.size - 1) + 1):
            acf[k] += float(np.dot(v[: v.size - k], v[k:]))
    if acf[0] <= 0:
        return 0
    below = np.flatnonzero(acf[1:] / acf[0] < HAC_RHO)
    first = int(below[0]) + 1 if below.size else top
    return int(min(top, 2 * first))


def _meat(J, r, groups) -> np.ndarray:
    """``S = Σ_g Σ_|k|≤L_g (1 − |k|/(L_g+1)) Σ_t g_t g_{t+k}ᵀ``, ``g_t = J_t r_t``: the Newey–West
    (Bartlett-kernel) estimate of the covariance of the gradient ``Jᵀr``, lags taken within each
    contiguous stretch of one signal, stretches and signals independent. Each signal's residuals are
    first scaled up to unit RMS if below it (the noise is at least its estimate, as ``s² ≥ 1``)."""
    p = J.shape[1]
    S = np.zeros((p, p))
    for stretches in groups:
        idx = np.concatenate(stretches)
        rms = math.sqrt(float(np.mean(r[idx] ** 2)))
        if rms == 0:  # an exact match: the nominal, independent noise
            S += J[idx].T @ J[idx]
            continue
        rr = r / rms if rms < 1 else r
        L = _bandwidth(stretches, rr)
        for s in stretches:
            g = J[s] * rr[s][:, None]
            S += g.T @ g
            for k in range(1, min(L, s.size - 1) + 1):
                c = (1.0 - k / (L + 1.0)) * (g[:-k].T @ g[k:])
                S += c + c.T
    return S


def sandwich_covariance(J, r, groups):
    """The sandwich (HAC) covariance of the least-squares estimate in log-parameter,
    ``cov = m/(m−n) · A⁺ S A⁺``, ``A = JᵀJ``, ``S`` the Newey–West covariance of ``Jᵀr``
    (:func:`_meat`): the residuals need not be independent. Returns the σ (∞ for a key without
    effect or the main part of a direction the data do not see), the correlations, and per key the
    variance ratio ``S_ii/A_ii`` (the one-key sandwich over the white unit-noise variance)."""
    m, n = J.shape
    S = _meat(J, r, groups) * (m / (m - n) if m > n else 1.0)
    s, vt, tiny = _svd(J)
    inv = np.where(tiny, 0.0, 1.0 / np.where(tiny, 1.0, s) ** 2)
    Ainv = (vt.T * inv) @ vt
    cov = Ainv @ S @ Ainv
    sd = np.sqrt(np.abs(np.diag(cov)))
    norms = np.linalg.norm(J, axis=0)
    sd[norms <= norms.max() * SVD_CUTOFF] = np.inf
    for i in np.flatnonzero(tiny):
        sd[np.abs(vt[i]) > 0.5] = np.inf
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
        ratio = np.diag(S) / norms**2
    return sd, corr, np.where(norms > 0, ratio, np.inf)
