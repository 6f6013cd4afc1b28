"""The per-point outputs of every sweep (a leaf module: the points runners of the engine, of the
delay models and of the wave solver all fill these keys, and none needs the others to know them)."""

__all__ = ["OUTPUTS"]

#: per-point outputs: name -> units
OUTPUTS = {
    "bit_speed_max": "rad/s", "bit_speed_min": "rad/s", "bit_speed_mean": "rad/s", "period": "s",
    "stick_fraction": "1", "severity": "1", "regime": "", "status": "", "time_to_steady": "s",
    "bounce_fraction": "1",  # bit–rock (delay) models only; NaN for the others
}
