"""Defaults of the optional entries of the model kernel contract (see stickslip.models.base)."""

import math

from numba import njit


@njit(cache=True, error_model="numpy")
def no_curvature(P, tw, tT, mode, ye, sc):
    """No bound on the slip dynamics' nonlinearity: no certified basin of steady rotation."""
    return math.inf, 0.0


@njit(cache=True, error_model="numpy")
def no_gap(P, tw, tT, M, H, t, y, c):
    """The switching function of a model without gap contacts (never called)."""
    return 1.0


@njit(cache=True, error_model="numpy", inline="always")
def always_active(P, M, c):
    """Every contact switches in every mode of the others (the default)."""
    return True


@njit(cache=True, error_model="numpy", inline="always")
def no_after_switch(P, tw, tT, M, H, t, y, c):
    """A switch changes no other contact's mode and no state (the default)."""
    return None


@njit(cache=True, error_model="numpy", inline="always")
def no_lag(P):
    """The delay of a model without memory (never called)."""
    return 0.0


@njit(cache=True, error_model="numpy", inline="always")
def no_prehistory(P, y, PRE):
    """The pre-history of a model without memory (never called)."""
    return None
