"""Fixed-step explicit Runge-Kutta integration kernels, compiled with numba.

Two methods share one driver loop (:func:`_drive`):

* :func:`integrate`: classical Runge-Kutta (RK4), 4 right-hand-side evaluations per step, the default;
* :func:`integrate_high_order`: the 8th-order Dormand-Prince tableau DOP853 (the 12-stage 8th-order
  solution of ``scipy.integrate``'s DOP853, used here with a fixed step and no error estimate),
  12 evaluations per step. For a smooth oscillation its global error falls as dt^8, so it reaches
  a given accuracy at a much larger step than RK4 (``bench/kernel.py``).

Wear booking. The kernels deposit the depth per passage of the contact point (eqs. 16-19, scaled
by the run's wear scale) on the profile grid: each grid node receives the integral, along the arc
the contact sweeps, of the depth times the node's linear-interpolation basis. A constant depth is
so booked exactly uniform whatever the ratio of steps to cells (no grid ripple that could grow
like a polygon). The caller applies the accumulated depth to the profile once per revolution,
which is eq. (15): the point in contact now was last in contact one revolution ago.

* RK4 books the depth at the start of each step over the whole step's arc: a left-point rule, first
  order in dt (the deposit lags by half a step). At 4e-5 s that is 0.074 rad at f2 = 586 Hz: the
  order-20 wear of a revolution is 7 % off, growth figures 5-14 % (``bench/growth_point.py``). It is
  kept as it was, so RK4 results stay bit for bit.
* DOP853 books the depth *through* the step. The depth at its 8 stages with b_s != 0 (from the
  contact force and creepage each stage evaluates anyway, at the exact wheel angle of t + c_s dt)
  gives the Legendre moments int_0^1 d(s) P_k(2 s - 1) ds, k = 0..3, by the step's own quadrature
  sum_s b_s d_s P_k(2 c_s - 1): the method applied to q' = d P_k, so they carry its order. They
  make the L2 projection of the depth onto cubics in time over the step, which is integrated
  exactly against the basis along the arc (:func:`_deposit_wear_cubic`).

Why not a continuous extension of the state: scipy's 7th-order dense output of DOP853 costs 3 more
right-hand sides per step (+25 %), and the depth would then still need a contact evaluation at
each sub-point; a cubic Hermite interpolant from the step's end-point derivatives is free but
O(dt^4) in the state, ~1 % of the oscillation at omega2 dt = 1.5. The projection evaluates nothing
more: 8 wear-law calls, a 4 x 8 matrix product and ~20 flops per grid cell swept, ~12 % of a step.
Error: at the order it books, the deposit's error is second order in the cubic's (the resonant
component sees the square of the projection error): for a wave turning phi rad per step, 1e-6 at
phi = 1.44 (f2 at 4e-4 s), 2.5e-4 at 2.9 (2 f2), 5e-3 at 4.3 (3 f2), falling as phi^8; the cubic's
first-order error is booked as aliases at orders m +- k x (steps per revolution), ~5e-5 of the
wave at phi = 1.44 (``tests/model/test_wear_booking.py``). At such steps the trajectory limits instead:
at 4e-4 s DOP853 shifts f2 by -7.5e-4 Hz and the limit-cycle amplitude by -6e-4 (RK4 at 4e-5 s:
-2.3e-3 Hz, -2.8e-4), and growth figures are within 1 % of the converged ones (3 % at 4.5e-4 s,
10 % at 5e-4 s). Cost: a DOP853 step with wear costs ~3 RK4 steps, so a revolution at 4e-4 s
takes ~1/3.3 of one with RK4 at 4e-5 s (~175 vs ~570 us at 300 km/h), with the unbalance's cos and
sin taken by angle addition within the step (2 trigonometric calls per step instead of 24).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._jit import njit
from ..laws.wear import wear_depth_per_passage, wear_work_density
from .equations import rhs_into, rhs_into_turned
from .profile import turn_fraction
from .state import (
    P_BW,
    P_KW_MILD,
    P_KW_SEVERE,
    P_OMEGA,
    P_RHO,
    P_SPEED,
    P_THETA0,
    P_WEAR_LAW,
    P_WEAR_SCALE,
    P_WW_THRESHOLD,
)

__all__ = [
    "Integration",
    "integrate",
    "integrate_high_order",
    "integrate_runs",
    "DIVERGENCE_LIMIT",
    "METHOD_ORDER",
    "KERNELS",
    "METHOD_CODES",
]

#: States beyond this magnitude are taken as divergence (metres, m/s): a wheelset ten metres
#: off or at 10 m/s relative to its equilibrium is no longer the modelled physics.
DIVERGENCE_LIMIT = 10.0

_RK4 = 0
_DOP853 = 1


#: A float64 array (states, the packed parameters, the profile, the wear accumulator).
Array = np.ndarray


class Integration(NamedTuple):
    """What :func:`integrate` and :func:`integrate_high_order` return (a tuple, so it also unpacks
    as ``trajectory, steps_done, min_fz, contact_lost_steps``)."""

    #: States every ``record_stride`` steps including the start (rows; columns as :mod:`.state`).
    trajectory: np.ndarray
    #: Steps completed: less than ``n_steps`` when the state diverged (:data:`DIVERGENCE_LIMIT`).
    steps_done: int
    #: The smallest normal force seen [N] (taken at the start of each step).
    min_fz: float
    #: Steps with Fz <= 0 (contact lost).
    contact_lost_steps: int


#: Nominal order of each public integrator.
METHOD_ORDER = {"integrate": 4, "integrate_high_order": 8}

# DOP853: the 12 stages of the 8th-order solution, transcribed from
# scipy/integrate/_ivp/dop853_coefficients.py (scipy 1.17; Hairer, Norsett & Wanner, Solving
# Ordinary Differential Equations I, 2nd ed., Section II.10). tests/model/test_kernel_methods.py checks
# them against the installed scipy. Row s of _DOP853_A holds a[s, 0..s-1] (zero-padded).
_DOP853_STAGES = 12
_DOP853_C = np.array(
    [
        0.0,
        0.526001519587677318785587544488e-01,
        0.789002279381515978178381316732e-01,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        0.333333333333333333333333333333,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
    ]
)
_DOP853_A = np.zeros((_DOP853_STAGES, _DOP853_STAGES))
_DOP853_A[1, 0] = 5.26001519587677318785587544488e-2
_DOP853_A[2, :2] = (1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2)
_DOP853_A[3, :3] = (2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2)
_DOP853_A[4, :4] = (
    2.41365134159266685502369798665e-1,
    0.0,
    -8.84549479328286085344864962717e-1,
    9.24834003261792003115737966543e-1,
)
_DOP853_A[5, :5] = (
    3.7037037037037037037037037037e-2,
    0.0,
    0.0,
    1.70828608729473871279604482173e-1,
    1.25467687566822425016691814123e-1,
)
_DOP853_A[6, :6] = (
    3.7109375e-2,
    0.0,
    0.0,
    1.70252211019544039314978060272e-1,
    6.02165389804559606850219397283e-2,
    -1.7578125e-2,
)
_DOP853_A[7, :7] = (
    3.70920001185047927108779319836e-2,
    0.0,
    0.0,
    1.70383925712239993810214054705e-1,
    1.07262030446373284651809199168e-1,
    -1.53194377486244017527936158236e-2,
    8.27378916381402288758473766002e-3,
)
_DOP853_A[8, :8] = (
    6.24110958716075717114429577812e-1,
    0.0,
    0.0,
    -3.36089262944694129406857109825,
    -8.68219346841726006818189891453e-1,
    2.75920996994467083049415600797e1,
    2.01540675504778934086186788979e1,
    -4.34898841810699588477366255144e1,
)
_DOP853_A[9, :9] = (
    4.77662536438264365890433908527e-1,
    0.0,
    0.0,
    -2.48811461997166764192642586468,
    -5.90290826836842996371446475743e-1,
    2.12300514481811942347288949897e1,
    1.52792336328824235832596922938e1,
    -3.32882109689848629194453265587e1,
    -2.03312017085086261358222928593e-2,
)
_DOP853_A[10, :10] = (
    -9.3714243008598732571704021658e-1,
    0.0,
    0.0,
    5.18637242884406370830023853209,
    1.09143734899672957818500254654,
    -8.14978701074692612513997267357,
    -1.85200656599969598641566180701e1,
    2.27394870993505042818970056734e1,
    2.49360555267965238987089396762,
    -3.0467644718982195003823669022,
)
_DOP853_A[11, :11] = (
    2.27331014751653820792359768449,
    0.0,
    0.0,
    -1.05344954667372501984066689879e1,
    -2.00087205822486249909675718444,
    -1.79589318631187989172765950534e1,
    2.79488845294199600508499808837e1,
    -2.85899827713502369474065508674,
    -8.87285693353062954433549289258,
    1.23605671757943030647266201528e1,
    6.43392746015763530355970484046e-1,
)
_DOP853_B = np.array(
    [
        5.42937341165687622380535766363e-2,
        0.0,
        0.0,
        0.0,
        0.0,
        4.45031289275240888144113950566,
        1.89151789931450038304281599044,
        -5.8012039600105847814672114227,
        3.1116436695781989440891606237e-1,
        -1.52160949662516078556178806805e-1,
        2.01365400804030348374776537501e-1,
        4.47106157277725905176885569043e-2,
    ]
)


#: The DOP853 kernel books the wear depth through each step as a cubic in time (see the module docstring).
_WEAR_DEGREE = 3


def _wear_projection_matrix(degree: int) -> np.ndarray:
    """Monomial coefficients a_k (rows, k = 0..degree) of the L2 projection of the depth onto
    polynomials of ``degree`` in the step fraction s in [0, 1], from the depth at each stage (columns).

    The Legendre moments int_0^1 d(s) P_k(2 s - 1) ds are taken with the step's own quadrature,
    sum_s b_s d_s P_k(2 c_s - 1): that is the Runge-Kutta step applied to q' = d(t, x(t)) P_k, so
    the moments carry the method's order (for a depth that is a polynomial in time, exact up to
    degree 7 - k).
    """
    from numpy.polynomial import Legendre, Polynomial

    matrix = np.zeros((degree + 1, _DOP853_STAGES))
    for k in range(degree + 1):
        shifted = Legendre.basis(k, domain=[0.0, 1.0])  # P_k(2 s - 1)
        in_s = shifted.convert(kind=Polynomial, domain=[-1.0, 1.0], window=[-1.0, 1.0]).coef
        weights = (2 * k + 1) * _DOP853_B * shifted(_DOP853_C)
        for power, value in enumerate(in_s):
            matrix[power] += value * weights
    return matrix


_WEAR_FROM_STAGES = _wear_projection_matrix(_WEAR_DEGREE)
#: The stages whose depth enters the projection (b_s != 0).
_WEAR_STAGES = tuple(int(s) for s in np.flatnonzero(_DOP853_B))
#: The same stages as an array (the final sum of _drive runs over them: b_s != 0).
_WEAR_STAGES_ARRAY = np.array(_WEAR_STAGES, dtype=np.int64)
#: The nonzero a_sj of each stage s: their columns j in order (zero-padded) and how many.
_A_COUNT = np.array([np.count_nonzero(row) for row in _DOP853_A], dtype=np.int64)
_A_COLUMNS = np.zeros((_DOP853_STAGES, _DOP853_STAGES), dtype=np.int64)
for _s in range(1, _DOP853_STAGES):
    _A_COLUMNS[_s, : _A_COUNT[_s]] = np.flatnonzero(_DOP853_A[_s])
del _s
# short names for the stage sums of _drive
_A, _B, _C = _DOP853_A, _DOP853_B, _DOP853_C


@njit
def _hat_integral(x):
    """Integral of the linear interpolation basis max(0, 1 - |u|) from -infinity to x (cell units)."""
    if x <= -1.0:
        return 0.0
    if x <= 0.0:
        return 0.5 * (x + 1.0) * (x + 1.0)
    if x <= 1.0:
        return 1.0 - 0.5 * (1.0 - x) * (1.0 - x)
    return 1.0


@njit
def _deposit_wear(t, fy, vry, p, wear, dt):
    """Book the wear of the step starting at t, from the contact force and creepage there."""
    ww = wear_work_density(fy, vry, p[P_SPEED], p[P_BW], int(p[P_WEAR_LAW]))
    depth = p[P_WEAR_SCALE] * wear_depth_per_passage(ww, p[P_KW_MILD], p[P_KW_SEVERE], p[P_WW_THRESHOLD], p[P_RHO])
    n = wear.shape[0]
    # the contact sweeps the arc [ua, ub] (in grid cells) during the step; each grid node gets the
    # integral of its linear-interpolation basis over that arc, so a constant depth books exactly
    # uniform wear whatever the ratio of steps to cells (no grid ripple that could grow like a polygon)
    ua = turn_fraction((p[P_THETA0] + p[P_OMEGA] * t) / (2.0 * math.pi)) * n
    ub = ua + p[P_OMEGA] * dt * n / (2.0 * math.pi)
    first = int(math.floor(ua)) - 1
    last = int(math.floor(ub)) + 1
    for j in range(first, last + 1):
        weight = _hat_integral(ub - j) - _hat_integral(ua - j)
        if weight > 0.0:
            wear[j % n] += depth * weight


@njit
def _stage_depth(fy, vry, p):
    """Wear depth per passage (eqs. 16-19, times the run's wear scale) at one contact evaluation."""
    ww = wear_work_density(fy, vry, p[P_SPEED], p[P_BW], int(p[P_WEAR_LAW]))
    return p[P_WEAR_SCALE] * wear_depth_per_passage(ww, p[P_KW_MILD], p[P_KW_SEVERE], p[P_WW_THRESHOLD], p[P_RHO])


@njit
def _deposit_wear_cubic(t, depth, p, wear, dt):
    """Book the wear of the DOP853 step starting at t from the depth at its stages.

    ``depth[s]`` is the depth per passage at the contact evaluation of stage s (only the stages
    with b_s != 0 are read). The depth through the step is its L2 projection onto cubics in the
    step fraction s (:func:`_wear_projection_matrix`), integrated exactly, along the arc the
    contact sweeps, against each grid node's linear-interpolation basis. The constant part is
    booked as :func:`_deposit_wear` books it (exactly uniform, whatever the step); the cubic's
    other terms cell by cell from their moments.
    """
    n = wear.shape[0]
    # the coefficients from the differences to stage 0: the rows k >= 1 of the matrix sum to zero
    # (up to rounding), so a constant depth gets exactly a1 = a2 = a3 = 0
    d0 = depth[0]
    a0 = d0
    a1 = 0.0
    a2 = 0.0
    a3 = 0.0
    for s in _WEAR_STAGES:
        dd = depth[s] - d0
        a0 += _WEAR_FROM_STAGES[0, s] * dd
        a1 += _WEAR_FROM_STAGES[1, s] * dd
        a2 += _WEAR_FROM_STAGES[2, s] * dd
        a3 += _WEAR_FROM_STAGES[3, s] * dd
    ua = turn_fraction((p[P_THETA0] + p[P_OMEGA] * t) / (2.0 * math.pi)) * n
    span = p[P_OMEGA] * dt * n / (2.0 * math.pi)
    per_span = 1.0 / span
    ub = ua + span
    first = int(math.floor(ua)) - 1
    last = int(math.floor(ub)) + 1
    for j in range(first, last + 1):
        weight = _hat_integral(ub - j) - _hat_integral(ua - j)
        if weight > 0.0:
            wear[j + n if j < 0 else (j - n if j >= n else j)] += a0 * weight  # -1 <= j < 2 n
    if a1 == 0.0 and a2 == 0.0 and a3 == 0.0:
        return
    # a1 s + a2 s^2 + a3 s^3 with s = (u - ua) / span, on each piece [lo, hi] of a cell [c, c + 1]:
    # node c's basis there is 1 - (u - c), node c + 1's is u - c. With the moments
    # m_k = int s^k du = span (sh^(k+1) - sl^(k+1)) / (k + 1) (sl, sh: s at lo and hi),
    # int poly du = sum a_k m_k and int poly (u - c) du = (ua - c) sum a_k m_k + span sum a_k m_(k+1).
    c = int(math.floor(ua))
    sl2 = 0.0  # powers of s at the piece's start (the arc starts at s = 0)
    sl3 = 0.0
    sl4 = 0.0
    sl5 = 0.0
    while True:
        last_piece = ub <= c + 1.0
        sh = 1.0 if last_piece else (c + 1.0 - ua) * per_span
        sh2 = sh * sh
        sh3 = sh2 * sh
        sh4 = sh3 * sh
        sh5 = sh4 * sh
        m1 = span * (sh2 - sl2) * 0.5
        m2 = span * (sh3 - sl3) * (1.0 / 3.0)
        m3 = span * (sh4 - sl4) * 0.25
        m4 = span * (sh5 - sl5) * 0.2
        whole = a1 * m1 + a2 * m2 + a3 * m3
        to_right = (ua - c) * whole + span * (a1 * m2 + a2 * m3 + a3 * m4)
        left = c if c < n else c - n
        right = c + 1 if c + 1 < n else c + 1 - n
        wear[left] += whole - to_right
        wear[right] += to_right
        if last_piece:
            break
        c += 1
        sl2, sl3, sl4, sl5 = sh2, sh3, sh4, sh5


@njit
def _drive(x0, t0, dt, n_steps, p, profile, record_stride, wear, method):
    """The loop shared by the public integrators; ``method`` is _RK4 or _DOP853.

    Everything but the stage arithmetic and the wear booking is common: Fz bookkeeping from the
    step's first evaluation, the divergence check and the recording (see the module docstring for
    the two bookings). The stage code sits in the
    loop rather than in step functions: with separate step functions (also with
    ``inline="always"``) RK4 measured up to ~10 % slower; this way it runs as fast as, and bit for
    bit like, the RK4-only loop it replaces.
    """
    # numba's numpy error model gives 0 for an integer division by zero (no exception): refuse it here
    if record_stride < 1:
        raise ValueError("record_stride must be >= 1")
    book_wear = p[P_WEAR_SCALE] > 0.0
    if book_wear and wear.shape[0] == 0:
        raise ValueError("a run that books wear needs a wear accumulator of the profile's size")
    n_states = x0.shape[0]
    n_records = n_steps // record_stride + 1
    traj = np.empty((n_records, n_states))
    x = x0.copy()
    k1 = np.empty(n_states)  # RK4 stages
    k2 = np.empty(n_states)
    k3 = np.empty(n_states)
    k4 = np.empty(n_states)
    k = np.empty((_DOP853_STAGES if method == _DOP853 else 1, n_states))  # DOP853 stages
    depth = np.zeros(_DOP853_STAGES if method == _DOP853 else 1)  # DOP853: wear depth at each stage
    tmp = np.empty(n_states)
    traj[0] = x
    record = 1
    min_fz = np.inf
    lost = 0
    half = 0.5 * dt
    # DOP853: the wheel angle at stage s is the step's angle plus omega c_s dt; its cosine and sine
    # (the unbalance forcing) by angle addition: 2 instead of 24 trigonometric calls per step
    stage_cos = np.cos(p[P_OMEGA] * _DOP853_C * dt)
    stage_sin = np.sin(p[P_OMEGA] * _DOP853_C * dt)
    turn_cos = np.empty(_DOP853_STAGES)
    turn_sin = np.empty(_DOP853_STAGES)
    for step in range(n_steps):
        t = t0 + step * dt
        if method == _DOP853:
            # x <- x + dt sum_s b_s k_s, k_s = f(t + c_s dt, x + dt sum_{j<s} a_sj k_j), summed over
            # the nonzero a_sj in column order (the same operations, bit for bit, as the sums written out)
            wt = p[P_THETA0] + p[P_OMEGA] * t
            cw = math.cos(wt)
            sw = math.sin(wt)
            for s in range(1, _DOP853_STAGES):
                turn_cos[s] = cw * stage_cos[s] - sw * stage_sin[s]
                turn_sin[s] = sw * stage_cos[s] + cw * stage_sin[s]
            fz, fy, vry = rhs_into_turned(t, x, p, profile, k[0], cw, sw)
            if book_wear:
                depth[0] = _stage_depth(fy, vry, p)
            for s in range(1, _DOP853_STAGES):
                first = _A_COLUMNS[s, 0]
                for i in range(n_states):
                    tmp[i] = _A[s, first] * k[first, i]
                for j in _A_COLUMNS[s, 1 : _A_COUNT[s]]:
                    for i in range(n_states):
                        tmp[i] += _A[s, j] * k[j, i]
                for i in range(n_states):
                    tmp[i] = x[i] + dt * tmp[i]
                _, fy, vry = rhs_into_turned(t + _C[s] * dt, tmp, p, profile, k[s], turn_cos[s], turn_sin[s])
                if book_wear and _B[s] != 0.0:
                    depth[s] = _stage_depth(fy, vry, p)
            for i in range(n_states):
                tmp[i] = _B[0] * k[0, i]
            for s in _WEAR_STAGES_ARRAY[1:]:
                for i in range(n_states):
                    tmp[i] += _B[s] * k[s, i]
            for i in range(n_states):
                x[i] += dt * tmp[i]
            if book_wear:
                _deposit_wear_cubic(t, depth, p, wear, dt)
        else:
            fz, fy, vry = rhs_into(t, x, p, profile, k1)
            if book_wear:
                _deposit_wear(t, fy, vry, p, wear, dt)
            for i in range(n_states):
                tmp[i] = x[i] + half * k1[i]
            rhs_into(t + half, tmp, p, profile, k2)
            for i in range(n_states):
                tmp[i] = x[i] + half * k2[i]
            rhs_into(t + half, tmp, p, profile, k3)
            for i in range(n_states):
                tmp[i] = x[i] + dt * k3[i]
            rhs_into(t + dt, tmp, p, profile, k4)
            for i in range(n_states):
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        if fz < min_fz:
            min_fz = fz
        if fz <= 0.0:
            lost += 1
        finite = True
        for i in range(n_states):
            if not (abs(x[i]) < DIVERGENCE_LIMIT):  # also catches NaN
                finite = False
        if not finite:
            return traj[:record], step, min_fz, lost
        if (step + 1) % record_stride == 0:
            traj[record] = x
            record += 1
    return traj[:record], n_steps, min_fz, lost


@njit
def integrate(
    x0: Array, t0: float, dt: float, n_steps: int, p: Array, profile: Array, record_stride: int, wear: Array
) -> Integration:
    """Integrate from (t0, x0) for n_steps of dt [s] with RK4.

    Returns an :class:`Integration` ``(trajectory, steps_done, min_fz, contact_lost_steps)``: states
    every ``record_stride`` steps including the start (rows), the number of steps completed (less
    than n_steps when the state diverged), the smallest normal force seen [N], and the number of
    steps with Fz <= 0. Wear is accumulated into ``wear`` when the run's wear scale is > 0.
    """
    trajectory, steps_done, min_fz, lost = _drive(x0, t0, dt, n_steps, p, profile, record_stride, wear, _RK4)
    return Integration(trajectory, steps_done, min_fz, lost)


@njit
def integrate_high_order(
    x0: Array, t0: float, dt: float, n_steps: int, p: Array, profile: Array, record_stride: int, wear: Array
) -> Integration:
    """Integrate from (t0, x0) for n_steps of dt [s] with the fixed-step 8th-order DOP853 tableau.

    Same arguments, return values and divergence handling as :func:`integrate` (Fz, its minimum
    and the contact-lost count are taken at the start of each step, as there); a step costs 12
    right-hand-side evaluations instead of 4. Wear is booked through each step from the stages'
    contact evaluations (module docstring), accurate at the large steps the method allows.
    """
    trajectory, steps_done, min_fz, lost = _drive(x0, t0, dt, n_steps, p, profile, record_stride, wear, _DOP853)
    return Integration(trajectory, steps_done, min_fz, lost)


@njit
def integrate_runs(
    starts: Array,
    ends: Array,
    dt: float,
    n_steps: int,
    packed: Array,
    profiles: Array,
    wears: Array,
    method_code: int,
    steps_done: Array,
    min_fz: Array,
    contact_lost_steps: Array,
) -> None:
    """Several independent runs of ``n_steps`` from t = 0 in one call, run r as :func:`integrate`
    (``method_code`` 0) or :func:`integrate_high_order` (1) runs it, bit for bit.

    Row r of ``starts``, ``packed``, ``profiles`` and ``wears`` is run r's start state, parameters,
    profile and wear accumulator; its end state goes to row r of ``ends``, and its steps completed,
    smallest normal force [N] and steps with Fz <= 0 to ``steps_done[r]``, ``min_fz[r]`` and
    ``contact_lost_steps[r]``. For a loop that runs many short runs side by side (the seeded wear
    runs of a growth point, revolution by revolution), one call instead of one per run.
    """
    for r in range(starts.shape[0]):
        stride = n_steps if n_steps > 0 else 1  # the end state only (a zero-step run: its start)
        run = _drive(starts[r], 0.0, dt, n_steps, packed[r], profiles[r], stride, wears[r], method_code)
        traj, done, fz, lost = run
        ends[r] = traj[traj.shape[0] - 1]
        steps_done[r] = done
        min_fz[r] = fz
        contact_lost_steps[r] = lost


#: The kernels by method name, as the wear settings name them (``WearSettings.method``).
KERNELS = {"rk4": integrate, "dop853": integrate_high_order}
#: The code :func:`integrate_runs` takes for each method name.
METHOD_CODES = {"rk4": _RK4, "dop853": _DOP853}
