"""Periodic orbits, their stability, and complete bifurcation diagrams (issue 11).

``periodic_orbit`` shoots on the Poincaré section at maxima of the bit speed with the exact
event-driven integrator (the engine's generic ``flow`` entry point), so it works for every model;
``continuation`` follows equilibria and periodic orbits by pseudo-arclength and locates Hopf
points, folds, grazing and period doubling; strongly unstable slip orbits switch to multiple
shooting (``multiple``). ``curves.window_curves`` follows the Hopf and grazing points in two keys.
"""

from .basins import basins
from .continuation import continuation
from .shooting import PeriodicOrbit, periodic_orbit

__all__ = ["periodic_orbit", "PeriodicOrbit", "continuation", "basins"]
