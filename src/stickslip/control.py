"""Top-drive controllers: tuning, reflection coefficient, linear stability of steady rotation.

The physics is in :mod:`stickslip.models.top_drive`; this module analyses a config's drive. A model
supports it by declaring ``Model.top_drive_view``: ``top_drive_view(config) -> dict`` with ``block``
(its packed top-drive parameter block), ``inertia`` and ``damping`` (the top's J and C, SI),
``impedance`` (a callable giving ζ of the top pipe section, N·m·s/rad, or raising a one-line
ConfigError) and ``modes`` (the string's first torsional frequencies with the top held, Hz).

Reflection coefficient of the top for torsional waves (Aarsnes, di Meglio & Shor 2018;
Kyllingstad & Nessjøen 2009): ``R(f) = |(C(iω) − ζ)/(C(iω) + ζ)|`` with the drive's mechanical
impedance ``C(s)`` (``ts = −C(s) Ω_top`` for perturbations); for a PI drive ``C = kp + ki/s + I s``
(+ the top damping C_top). R = 1: every wave is reflected (a stiff drive); R = 0: absorbed.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .config import load_config
from .errors import ConfigError
from .models import top_drive as td
from .system import engine_of, model_of, pack

__all__ = ["tune", "reflection_coefficient", "linear_stability", "controller_summary", "METHODS"]

METHODS = ("stiff", "soft_torque", "z_torque")


def _view(cfg):
    view = model_of(cfg).top_drive_view
    if view is None:
        raise ConfigError("model", f"model '{cfg.model}' has no top drive to analyse")
    return view(cfg)


def tune(config, method: str = "soft_torque") -> dict:
    """Top-drive settings computed from the string: ``{"top_drive.KEY": value (SI)}``, ready for
    ``config.replace(...)``. ``ω1`` is the string's first torsional mode (top held), ``ζ = J√(Gρ)``
    the characteristic impedance of the top pipe section, ``I`` the top-drive inertia.

    * ``"stiff"`` — a high-gain speed PI, mode "pi": ``kp = 2 I ω_b``, ``ki = I ω_b²``,
      ``ω_b = 4 ω1`` (a critically damped double pole of the drive's own loop; Åström &
      Hägglund 2006, ch. 6).
    * ``"soft_torque"`` — the tuned PI of SoftTorque/SoftSpeed (Kyllingstad & Nessjøen 2009,
      SPE/IADC-119660): ``ki = I ω1²`` cancels the inertia at ω1 and ``kp = ζ − C_top`` matches
      the pipe, so the reflection coefficient is minimal (zero) at the first mode.
    * ``"z_torque"`` — Z-Torque impedance matching (Dwars et al. 2015, SPE/IADC-173037): the
      drive emulates ``ζ`` (kp_eff = ζ) by torque feedback ``(ts − ts_lp)/ζ`` on the set point of
      the stiff PI above, the torque high-passed at ``1/τ_f = ω1/10``.
    """
    cfg = load_config(config)
    if method not in METHODS:
        raise ConfigError("method", f"must be one of {', '.join(map(repr, METHODS))}, got {method!r}")
    view = _view(cfg)
    inertia = view["inertia"]
    if not np.isfinite(inertia):
        raise ConfigError("top_drive.inertia", "missing required value (the tunings need the drive's inertia)")
    w1 = 2.0 * np.pi * view["modes"][0]
    if method == "stiff":
        kp, ki = td.stiff_gains(inertia, w1)
        out = {"mode": "pi", "kp": kp, "ki": ki}
    elif method == "soft_torque":
        kp, ki = td.soft_torque_gains(inertia, w1, view["impedance"](), view["damping"])
        out = {"mode": "soft_torque", "kp": kp, "ki": ki}
    else:
        out = {"mode": "z_torque", **td.z_torque_settings(inertia, w1, view["impedance"]())}
    return {f"top_drive.{k}": (v if isinstance(v, str) else float(v)) for k, v in out.items()}


def _frequencies(frequencies):
    f = np.atleast_1d(np.asarray(frequencies, dtype=float))
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ConfigError("frequencies", "expected positive, finite frequencies (Hz)")
    return f


def reflection_coefficient(config, frequencies) -> xr.DataArray:
    """``R(f) = |(C(iω) − ζ)/(C(iω) + ζ)|`` of the config's top drive at ``frequencies`` (Hz).

    ``C(s)`` is the drive's mechanical impedance from its packed controller
    (:func:`stickslip.models.top_drive.transfer`: inertia, top damping, controller, rate-limit lag;
    speed mode: C = ∞, R = 1), ζ the characteristic impedance of the top pipe section. Attributes:
    ``impedance`` (ζ), ``first_modes`` (Hz), ``top_mode``.
    """
    cfg = load_config(config)
    f = _frequencies(frequencies)
    view = _view(cfg)
    zeta = float(view["impedance"]())
    C = td.transfer(view["block"], view["inertia"], view["damping"], 2j * np.pi * f)
    with np.errstate(invalid="ignore"):
        R = np.where(np.isinf(C), 1.0, np.abs((C - zeta) / (C + zeta)))
    return xr.DataArray(R, coords={"frequency": ("frequency", f, {"units": "Hz"})}, dims="frequency",
                        name="reflection_coefficient",
                        attrs={"long_name": "torsional reflection coefficient at the top", "units": "1",
                               "impedance": zeta, "first_modes": np.asarray(view["modes"], float),
                               "top_mode": cfg.get("top_drive.mode")})


def linear_stability(config) -> dict:
    """Linear stability of steady rotation at the config's operating point.

    The whole linearised model — string, drive and controller states — about its steady rotation
    (the model's equilibrium, refined by Newton in the compiled engine), in any top-drive mode:
    ``{"stable": bool, "eigenvalues": complex array (1/s), "bit_speed": rad/s}``. Where no steady
    rotation exists: stable False, no eigenvalues, bit speed NaN.
    """
    cfg = load_config(config)
    if getattr(cfg.spec, "stability", None) is not None:  # a delay model: characteristic roots
        return cfg.spec.stability(cfg)
    eng = engine_of(cfg)
    P, tw, tT = pack(cfg.params)
    y = np.zeros(eng.NS)
    if not eng.steady_rotation(P, tw, tT, y) or y[eng.SPEED] == 0.0:
        return {"stable": False, "eigenvalues": np.empty(0, complex), "bit_speed": np.nan}
    sc = np.zeros(eng.NS)
    tau = eng.point_scales(P, tw, tT, sc)
    mode = 1 if y[eng.SPEED] > 0 else -1
    ok, stable, yeq = eng.steady_equilibrium(P, tw, tT, mode, y, sc, tau)
    if not ok:
        return {"stable": False, "eigenvalues": np.empty(0, complex), "bit_speed": np.nan}
    eig = np.asarray(eng.jacobian_eigenvalues(P, tw, tT, mode, yeq, sc))
    return {"stable": bool(stable), "eigenvalues": eig[np.argsort(-eig.real)], "bit_speed": float(yeq[eng.SPEED])}


def controller_summary(config, *, progress=False) -> dict:
    """What ``stickslip controller`` prints: the drive, ζ, the first modes, R there, stability,
    and the three tunings. ``progress``: a line on stderr naming the stage under way, once the
    work has taken 3 s (None: when stderr is a terminal; :mod:`stickslip.progress`)."""
    from .progress import Progress

    cfg = load_config(config)
    with Progress("controller", total=4, unit="stage", progress=progress) as bar:
        bar.stage("modes and impedance of the string")
        view = _view(cfg)
        out = {"mode": cfg.get("top_drive.mode"), "gains": dict(cfg.params.drive.gains), "modes": list(view["modes"])}
        try:
            out["impedance"] = float(view["impedance"]())
        except ConfigError as exc:
            out["impedance"] = None
            out["impedance_error"] = str(exc)
        if out["impedance"] is not None:
            bar.update(1, "reflection coefficient")
            out["reflection_at_modes"] = list(reflection_coefficient(cfg, view["modes"]).values)
            bar.update(2, "tunings")
            out["tunings"] = {m: tune(cfg, m) for m in METHODS} if np.isfinite(view["inertia"]) else {}
        bar.update(3, "linear stability of steady rotation")
        out["stability"] = linear_stability(cfg)
        bar.update(4, "done")
    return out
