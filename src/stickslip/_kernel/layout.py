"""Layout of the flat float64 parameter vector ``P`` and state vector ``y`` used by the kernel.

Module-level integers are compile-time constants for numba. Everything is SI.

State ``y`` (5 entries, both models)::

    y[S_PHI]  bit angle φ1 (rad)
    y[S_X]    twist φ2 − φ1 (rad)           -- integrated directly, so the error control sees it
    y[S_W1]   bit speed Ω1 (rad/s)
    y[S_W2]   top speed Ω2 (rad/s)
    y[S_E]    drill string, PI mode: ∫(Ω_ref − Ω2) dt (rad); test rig: armature current i (A)
"""

# models
DRILL_STRING = 0
TEST_RIG = 1
# how the top end is driven
TOP_TORQUE = 0  # constant surface torque T2
TOP_SPEED = 1  # imposed surface speed Ω_ref
TOP_PI = 2  # PI speed controller
TOP_MOTOR = 3  # DC motor with armature circuit (test rig)
# friction laws
LAW_COULOMB = 0
LAW_PAVONE = 1
LAW_TABLE = 2

# parameter indices
I_MODEL = 0
I_TOP = 1
I_LAW = 2
I_J1 = 3  # bit / rotor inertia (kg m^2)
I_J2 = 4  # top drive / motor inertia (kg m^2)
I_K = 5  # string stiffness (N m/rad)
I_C1 = 6  # bit damping (N m s/rad)
I_CS = 7  # structural (string) damping on the relative speed (N m s/rad)
I_C2 = 8  # top damping / motor damping Cm (N m s/rad)
I_T2 = 9  # surface torque (N m), torque mode
I_W = 10  # reference surface speed (rad/s), speed and PI modes
I_KP = 11  # PI proportional gain (N m s/rad)
I_KI = 12  # PI integral gain (N m/rad)
I_R = 13  # armature resistance (ohm)
I_L = 14  # armature inductance (H)
I_KE = 15  # voltage constant (V s/rad)
I_KT = 16  # torque constant (N m/A)
I_TF = 17  # motor friction torque (N m), constant load as in the paper's eq. 8
I_V = 18  # supply voltage (V)
I_TS = 19  # static friction limit (N m)
I_TD = 20  # Coulomb dynamic torque (N m)
I_WR = 21  # WOB * bit radius (N m), Pavone
I_MUS = 22  # static friction coefficient
I_MUC = 23  # dynamic (Coulomb) friction coefficient
I_GAMMA = 24  # Pavone decay (s/rad)
NP = 25

S_PHI = 0
S_X = 1
S_W1 = 2
S_W2 = 3
S_E = 4
NS = 5

# modes of the bit
STUCK = 0
SLIP_POS = 1
SLIP_NEG = -1
AUTO = 99  # let the kernel decide from the initial state

# status codes of a run
ST_CONVERGED = 0
ST_NOT_CONVERGED = 1
ST_FAIL_STEP = 2  # step size underflow
ST_FAIL_STEPS = 3  # too many steps
ST_FAIL_NONFINITE = 4  # state became NaN/inf

# regime codes
RG_STEADY = 0
RG_STICK_SLIP = 1
RG_STUCK = 2
RG_OSCILLATING = 3
RG_UNKNOWN = 4

# summary vector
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
R_Y = 11  # 11..15: final state
NR = 16

# integrator settings vector
G_RTOL = 0
G_TAU = 1  # slowest time scale 1/ω (s): stationarity test and first step
G_SETTLE = 2  # stationarity must hold this long (s)
G_SSTOL = 3  # relative tolerance of the periodicity / stationarity tests
G_STOP = 4  # 1: stop as soon as the steady state is known
G_MAXSTEPS = 5
G_SX = 6  # scale of angles (rad)
G_SW = 7  # scale of speeds (rad/s)
G_SE = 8  # scale of the fifth state
G_TEND = 9  # batch entry points: the point's final time (s)
NG = 10
