"""Synthetic measurements: turn a simulation into a realistic measured file.

:func:`synthesize` resamples a simulation dataset to a data-acquisition rate, quantises the
angles to encoder counts, adds Gaussian sensor noise and, optionally, top-speed dropouts like
those of the real rig (smooth negative dips of about 200 rpm lasting about 15 ms).
:func:`write_measurement` writes such a dataset as ``.mat``, ``.csv`` or ``.tdms`` and returns
the channel map with which :func:`stickslip.experiment.readers.read_measurement` reads it back.
Identification tests use the pair to check that known parameters are recovered from data that
went through the same path as a real measurement.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from ..errors import DataError
from .channels import CHANNELS, unit_scale, write_channel_map
from .readers import FORMATS

__all__ = ["synthesize", "write_measurement", "DEFAULT_UNITS"]

#: units written by :func:`write_measurement` unless overridden (angles with a
#: ``counts_per_rev`` attribute are written as ``"count"``)
DEFAULT_UNITS = {
    "time": "s",
    "bit_speed": "rpm",
    "top_speed": "rpm",
    "bit_torque": "N*m",
    "surface_torque": "N*m",
    "wob": "N",
    "bit_angle": "rad",
    "top_angle": "rad",
    "current": "A",
}

_SPEEDS = ("bit_speed", "top_speed")
_ANGLES = {"bit_speed": "bit_angle", "top_speed": "top_angle"}
_TORQUES = ("bit_torque", "surface_torque")
_MAT_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]{0,62}$")
_COUNT = re.compile(r"\bcounts?\b")


# ---------------------------------------------------------------------------------------------
# synthesize


def synthesize(
    ds,
    *,
    sample_rate: float = 1000.0,
    counts_per_rev: int | None = 1000,
    speed_noise="0.5 rpm",
    torque_noise="0.02 N*m",
    wob_noise="2 N",
    dropout_rate: float = 0.0,
    dropout_depth="200 rpm",
    dropout_width="0.015 s",
    dropout_channels=("top_speed",),
    seed: int = 0,
    wob=None,
):
    """Make a measured-looking dataset from a simulation.

    Parameters
    ----------
    ds : xarray.Dataset
        Coordinate ``time`` (s) and any of ``bit_angle``, ``top_angle`` (rad), ``bit_speed``,
        ``top_speed`` (rad/s), ``bit_torque``, ``surface_torque`` (N·m), ``wob`` (N),
        ``current`` (A). A missing angle is integrated from its speed (trapezoidal, starting
        at 0).
    sample_rate : float
        Acquisition rate, Hz; every channel is linearly interpolated onto
        ``t0 + k / sample_rate``.
    counts_per_rev : int or None
        Encoder resolution; angles are quantised to ``floor(angle / 2π × counts_per_rev)``
        counts (``None``: not quantised). The quantised angles carry a ``counts_per_rev``
        attribute, which makes :func:`write_measurement` write them as counts.
    speed_noise, torque_noise, wob_noise : float or str
        Standard deviation of the white Gaussian noise added to speeds (rad/s or e.g.
        ``"0.5 rpm"``), torques (N·m) and weight on bit (N).
    dropout_rate : float
        Expected number of dropouts per second on each of ``dropout_channels`` (Poisson; the
        real rig shows about 3 per second on the top speed). Each dropout subtracts a Hann
        dip of ``dropout_depth`` (angular speed) and full width ``dropout_width`` (s); dips do
        not overlap. The injected samples are marked in a boolean ``<name>_dropout`` variable.
    dropout_channels : sequence of str
        Speed variables that get dropouts.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    wob : float or str, optional
        Constant weight on bit (N, or e.g. ``"500 N"``) to add or replace; noise is added.

    Returns
    -------
    xarray.Dataset
        The measured-looking signals in SI with ``units`` attributes; ``attrs`` record the
        synthesis settings.

    Raises
    ------
    DataError
        If ``ds`` has no usable time or signals, or a dropout channel is missing.
    ConfigError
        If a noise, depth or width argument is not a quantity of the right dimension.
    """
    from ..units import to_si

    rng = np.random.default_rng(seed)
    source = _source_time(ds)
    time = _acquisition_time(source, sample_rate)
    signals = _resampled_signals(ds, source, time)
    if wob is not None:
        signals["wob"] = np.full(time.size, to_si(wob, "force", "wob"))
    if not signals:
        expected = ", ".join(k for k in CHANNELS if k != "time")
        raise DataError("ds", f"no measurable variables; expected some of {expected}")

    noise = {
        "speed": to_si(speed_noise, "angular_speed", "speed_noise"),
        "torque": to_si(torque_noise, "torque", "torque_noise"),
        "wob": to_si(wob_noise, "force", "wob_noise"),
    }
    _add_noise(signals, noise, rng)
    injected = _add_dropouts(
        signals,
        dropout_channels,
        rate=dropout_rate,
        depth=to_si(dropout_depth, "angular_speed", "dropout_depth"),
        width=to_si(dropout_width, "time", "dropout_width"),
        sample_rate=sample_rate,
        rng=rng,
    )

    _quantise_angles(signals, counts_per_rev)
    settings = {
        "synthetic": "stickslip.experiment.synthetic.synthesize",
        "sample_rate": float(sample_rate),
        "counts_per_rev": float(counts_per_rev) if counts_per_rev else 0.0,
        "speed_noise": noise["speed"],
        "torque_noise": noise["torque"],
        "wob_noise": noise["wob"],
        "dropout_rate": float(dropout_rate),
        "seed": int(seed),
    }
    return _dataset(time, signals, injected, counts_per_rev, settings)


def _dataset(time, signals: dict, injected: dict, counts_per_rev, attrs: dict):
    """Assemble the output dataset: signals in CHANNELS order, then the injected-dropout masks."""
    import xarray as xr

    data_vars = {}
    for key in CHANNELS:
        if key in signals:
            data_vars[key] = ("time", signals[key], _var_attrs(key, counts_per_rev))
    for key, (mask, events) in injected.items():
        data_vars[f"{key}_dropout"] = ("time", mask, {"long_name": f"injected {key} dropout", "events": events})
    coords = {"time": ("time", time, {"units": "s", "long_name": "time"})}
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def _source_time(ds):
    if "time" not in ds.coords and "time" not in ds:
        raise DataError("ds.time", "the dataset needs a 'time' coordinate (s)")
    time = np.asarray(ds["time"].values, dtype=float)
    if time.ndim != 1 or time.size < 2 or not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0):
        raise DataError("ds.time", "must be a finite, strictly increasing vector of at least 2 samples")
    return time


def _acquisition_time(source, sample_rate: float):
    if not (isinstance(sample_rate, (int, float)) and math.isfinite(sample_rate) and sample_rate > 0):
        raise DataError("sample_rate", f"must be a positive number of Hz, got {sample_rate!r}")
    n = int(math.floor((source[-1] - source[0]) * sample_rate + 1e-9)) + 1
    if n < 2:
        raise DataError("sample_rate", f"{sample_rate:g} Hz gives fewer than 2 samples over the record")
    return source[0] + np.arange(n) / sample_rate


def _resampled_signals(ds, source, time) -> dict:
    from scipy.integrate import cumulative_trapezoid

    values = {}
    for key in CHANNELS:
        if key != "time" and key in ds.data_vars:
            values[key] = np.asarray(ds[key].values, dtype=float)
    for speed, angle in _ANGLES.items():
        if speed in values and angle not in values:
            values[angle] = cumulative_trapezoid(values[speed], source, initial=0.0)
    return {key: np.interp(time, source, v) for key, v in values.items()}


def _add_noise(signals: dict, noise: dict, rng) -> None:
    """Add white Gaussian noise in place: ``noise`` has the speed, torque and wob sigmas (SI)."""
    sigmas = {"wob": noise["wob"], **dict.fromkeys(_SPEEDS, noise["speed"])}
    sigmas.update(dict.fromkeys(_TORQUES, noise["torque"]))
    for key, values in signals.items():
        if sigmas.get(key):
            values += rng.normal(0.0, sigmas[key], values.size)


def _add_dropouts(signals: dict, channels, *, rate, depth, width, sample_rate, rng) -> dict:
    if rate < 0 or not math.isfinite(rate):
        raise DataError("dropout_rate", f"must be a non-negative number per second, got {rate!r}")
    out = {}
    if rate == 0:
        return out
    half = max(1, int(round(width * sample_rate / 2)))
    shape = np.hanning(2 * half + 3)[1:-1]  # 2*half+1 samples, all > 0
    for key in channels:
        if key not in signals:
            raise DataError("dropout_channels", f"no {key!r} to put dropouts on")
        values = signals[key]
        centres = _dropout_centres(values.size, rate / sample_rate, half, rng)
        mask = np.zeros(values.size, dtype=bool)
        for c in centres:
            values[c - half : c + half + 1] -= depth * shape
            mask[c - half : c + half + 1] = True
        out[key] = (mask, len(centres))
    return out


def _dropout_centres(n: int, per_sample: float, half: int, rng) -> list:
    """Poisson-drawn dip centres, away from the ends and at least 4 half-widths apart."""
    count = min(rng.poisson(per_sample * n), n - 2 * half)
    candidates = np.sort(rng.choice(np.arange(half, n - half), size=count, replace=False))
    kept = []
    for c in candidates:
        if not kept or c - kept[-1] > 4 * half:
            kept.append(int(c))
    return kept


def _quantise_angles(signals: dict, counts_per_rev) -> None:
    """Round angles down to whole encoder counts, in place (no-op without ``counts_per_rev``)."""
    if not counts_per_rev:
        return
    if not (isinstance(counts_per_rev, (int, float)) and counts_per_rev > 0):
        raise DataError("counts_per_rev", f"must be a positive number, got {counts_per_rev!r}")
    step = 2.0 * math.pi / counts_per_rev
    for key in ("bit_angle", "top_angle"):
        if key in signals:
            signals[key] = np.floor(signals[key] / step) * step


def _var_attrs(key: str, counts_per_rev) -> dict:
    _, unit, long_name = CHANNELS[key]
    attrs = {"units": unit, "long_name": long_name}
    if counts_per_rev and key in ("bit_angle", "top_angle"):
        attrs["counts_per_rev"] = float(counts_per_rev)
    return attrs


# ---------------------------------------------------------------------------------------------
# write_measurement


def write_measurement(
    ds,
    path,
    *,
    format: str | None = None,
    units: dict | None = None,
    names: dict | None = None,
    variables=None,
    time_channel: bool | None = None,
    tdms_group: str = "measurement",
    channels_path=None,
) -> dict:
    """Write a dataset as a measured file and return the matching channel map.

    Parameters
    ----------
    ds : xarray.Dataset
        SI signals on a ``time`` coordinate (s), e.g. from :func:`synthesize`.
    path : str or os.PathLike
        Output file.
    format : {"mat", "csv", "tdms"}, optional
        Default: from the extension of ``path``.
    units : dict, optional
        Unit written per variable, overriding :data:`DEFAULT_UNITS` (e.g. ``{"wob": "kN"}``).
        Angles with a ``counts_per_rev`` attribute default to ``"count"`` (integer counts,
        rounded).
    names : dict, optional
        Channel name in the file per variable (default: the variable name).
    variables : sequence of str, optional
        Variables to write (default: every channel variable of ``ds``). Writing only an angle
        makes the reader derive its speed.
    time_channel : bool, optional
        Write a time channel (default: yes for mat/csv; for tdms the time base is the channels'
        ``wf_increment``/``wf_start_offset`` properties). Without one, the map gets
        ``sample_rate`` (mat/csv, time then restarts at 0).
    tdms_group : str
        TDMS group name.
    channels_path : str or os.PathLike, optional
        Also write the channel map there as TOML.

    Returns
    -------
    dict
        The channel map (``{"channels": {...}, ...}``) for
        :func:`stickslip.experiment.readers.read_measurement`.
    """
    path = Path(path)
    fmt = format or FORMATS.get(path.suffix.lower())
    if fmt not in ("mat", "csv", "tdms"):
        raise DataError("format", f"cannot tell the format of {path.name}; use .mat, .csv, .tdms or format=")
    time = _source_time(ds)
    keys = _variables_to_write(ds, variables)
    with_time = (fmt != "tdms") if time_channel is None else bool(time_channel)
    entries, columns = {}, {}
    for key in (["time"] if with_time else []) + keys:
        values = time if key == "time" else np.asarray(ds[key].values, dtype=float)
        attrs = {} if key == "time" else dict(ds[key].attrs)
        entry, column = _encode(key, values, attrs, (units or {}).get(key), (names or {}).get(key, key))
        entries[key], columns[entry["name"]] = entry, column
    cmap = {"channels": entries}
    step = _uniform_step(time) if (not with_time or fmt == "tdms") else None
    if not with_time and fmt != "tdms":
        cmap["sample_rate"] = 1.0 / step
    if fmt == "tdms":
        cmap["tdms"] = {"group": tdms_group}
    writer = {"mat": _write_mat, "csv": _write_csv, "tdms": _write_tdms}[fmt]
    writer(path, columns, entries, step=step, start=float(time[0]), group=tdms_group)
    if channels_path is not None:
        write_channel_map(cmap, channels_path)
    return cmap


def _variables_to_write(ds, variables) -> list:
    present = [k for k in CHANNELS if k != "time" and k in ds.data_vars]
    if variables is None:
        if not present:
            raise DataError("ds", "no channel variables to write")
        return present
    for key in variables:
        if key not in present:
            have = ", ".join(present)
            raise DataError("variables", f"{key!r} is not a channel variable of the dataset (have: {have})")
    return [k for k in CHANNELS if k in variables]


def _encode(key: str, values, attrs: dict, unit: str | None, name: str):
    """SI values → (channel-map entry, column in the file unit)."""
    cpr = attrs.get("counts_per_rev")
    unit = unit or ("count" if cpr and key in ("bit_angle", "top_angle") else DEFAULT_UNITS[key])
    entry = {"name": str(name), "unit": unit}
    if _COUNT.search(unit):
        if not cpr:
            raise DataError(f"units.{key}", "unit 'count' needs a counts_per_rev attribute on the variable")
        entry["counts_per_rev"] = int(cpr) if float(cpr).is_integer() else float(cpr)
    scale = unit_scale(unit, CHANNELS[key][0], f"units.{key}", counts_per_rev=cpr)
    column = values / scale
    if _COUNT.search(unit) and np.all(np.isfinite(column)):
        column = np.round(column).astype(np.int64)
    return entry, column


def _uniform_step(time) -> float:
    step = np.diff(time)
    median = float(np.median(step))
    if np.any(np.abs(step - median) > 1e-6 * median):
        raise DataError("ds.time", "time is not uniformly sampled; write a time channel instead")
    return float((time[-1] - time[0]) / (time.size - 1))


def _write_mat(path: Path, columns: dict, entries: dict, **_):
    import scipy.io

    for key, entry in entries.items():
        if not _MAT_NAME.match(entry["name"]):
            raise DataError(f"names.{key}", f"{entry['name']!r} is not a valid MATLAB variable name")
    scipy.io.savemat(path, {name: column.reshape(-1, 1) for name, column in columns.items()})


def _write_csv(path: Path, columns: dict, entries: dict, **_):
    import pandas as pd

    pd.DataFrame(columns).to_csv(path, index=False, float_format="%.12g")


def _write_tdms(path: Path, columns: dict, entries: dict, *, step, start, group, **_):
    from nptdms import ChannelObject, GroupObject, RootObject, TdmsWriter

    by_name = {entry["name"]: (key, entry) for key, entry in entries.items()}
    objects = [RootObject(properties={"title": path.stem}), GroupObject(group)]
    for name, column in columns.items():
        key, entry = by_name[name]
        props = {"unit_string": entry["unit"]}
        if key != "time":
            props.update(wf_increment=step, wf_start_offset=start, wf_samples=int(column.size))
        if "counts_per_rev" in entry:
            props["counts_per_rev"] = float(entry["counts_per_rev"])
        objects.append(ChannelObject(group, name, column, properties=props))
    with TdmsWriter(path) as writer:
        writer.write_segment(objects)
