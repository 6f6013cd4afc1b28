"""Layout of the engine's settings vector ``G`` and summary vector ``R`` (every model alike).

Module-level integers are compile-time constants for numba. Everything is SI. Each model lays out
its own state and parameter vectors (:mod:`stickslip.models`).
"""

# integrator settings vector G (one row per point)
G_RTOL = 0
G_SSTOL = 1  # relative tolerance of the periodicity / stationarity tests
G_STOP = 2  # 1: stop as soon as the steady state is known
G_MAXSTEPS = 3
G_TEND = 4  # the point's final time (s)
G_INIT = 5  # initial state: INIT_* below
NG = 6

INIT_GIVEN = 0  # the given state and mode
INIT_REST = 1  # zero angles and speeds, imposed values set (the model's ``impose``)
INIT_EQUILIBRIUM = 2  # steady rotation at the operating point (failed if there is none)
INIT_STABLE = 3  # steady rotation where it exists and is linearly stable, else rest

# summary vector R: header, then the final state (NS entries)
R_STATUS = 0
R_REGIME = 1
R_T = 2
R_PERIOD = 3
R_MAX = 4
R_MIN = 5
R_MEAN = 6
R_STICK = 7
R_NSTEPS = 8
R_TSTEADY = 9
R_MODE = 10
R_Y = 11
NRH = 11
