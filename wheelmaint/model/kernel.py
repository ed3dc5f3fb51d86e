"""Fixed-step classical Runge-Kutta (RK4) integration kernel, compiled with numba.

The kernel also books wear: at every step the depth per passage of the contact point
(eqs. 16-19, scaled by the run's wear scale) is deposited on the profile grid at the contact
angle with linear (cloud-in-cell) weights, weighted by the fraction of a grid cell swept in the
step. The caller applies the accumulated depth to the profile once per revolution, which is
eq. (15): the point in contact now was last in contact one revolution ago.
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import njit
from ..laws.wear import wear_depth_per_passage, wear_work_density
from .equations import contact_state, rhs_into
from .state import (P_BW, P_KW_MILD, P_KW_SEVERE, P_OMEGA, P_RHO, P_SPEED, P_THETA0, P_WEAR_FORM, P_WEAR_SCALE,
                    P_WW_THRESHOLD)

__all__ = ["integrate", "DIVERGENCE_LIMIT"]

#: States beyond this magnitude are taken as divergence (metres, m/s): a wheelset ten metres
#: off or at 10 m/s relative to its equilibrium is no longer the modelled physics.
DIVERGENCE_LIMIT = 10.0


@njit
def _deposit_wear(t, x, p, profile, wear, dt):
    fz, fx, fy, vrx, vry, sdot = contact_state(t, x, p, profile)
    ww = wear_work_density(fy, vry, p[P_SPEED], p[P_BW], int(p[P_WEAR_FORM]))
    depth = p[P_WEAR_SCALE] * wear_depth_per_passage(ww, p[P_KW_MILD], p[P_KW_SEVERE], p[P_WW_THRESHOLD], p[P_RHO])
    n = wear.shape[0]
    cells_swept = p[P_OMEGA] * dt * n / (2.0 * math.pi)
    u = ((p[P_THETA0] + p[P_OMEGA] * (t + 0.5 * dt)) / (2.0 * math.pi)) % 1.0 * n
    j = int(u)
    frac = u - j
    wear[j % n] += depth * cells_swept * (1.0 - frac)
    wear[(j + 1) % n] += depth * cells_swept * frac


@njit
def integrate(x0, t0, dt, n_steps, p, profile, record_stride, wear):
    """Integrate from (t0, x0) for n_steps of dt [s] with RK4.

    Returns ``(trajectory, steps_done, min_fz, contact_lost_steps)``: states every
    ``record_stride`` steps including the start (rows), the number of steps completed (less than
    n_steps when the state diverged), the smallest normal force seen [N], and the number of steps
    with Fz <= 0. Wear is accumulated into ``wear`` when the run's wear scale is > 0.
    """
    n_states = x0.shape[0]
    n_records = n_steps // record_stride + 1
    traj = np.empty((n_records, n_states))
    x = x0.copy()
    k1 = np.empty(n_states)
    k2 = np.empty(n_states)
    k3 = np.empty(n_states)
    k4 = np.empty(n_states)
    tmp = np.empty(n_states)
    traj[0] = x
    record = 1
    min_fz = np.inf
    lost = 0
    book_wear = p[P_WEAR_SCALE] > 0.0
    half = 0.5 * dt
    for step in range(n_steps):
        t = t0 + step * dt
        if book_wear:
            _deposit_wear(t, x, p, profile, wear, dt)
        fz = rhs_into(t, x, p, profile, k1)
        if fz < min_fz:
            min_fz = fz
        if fz <= 0.0:
            lost += 1
        for i in range(n_states):
            tmp[i] = x[i] + half * k1[i]
        rhs_into(t + half, tmp, p, profile, k2)
        for i in range(n_states):
            tmp[i] = x[i] + half * k2[i]
        rhs_into(t + half, tmp, p, profile, k3)
        for i in range(n_states):
            tmp[i] = x[i] + dt * k3[i]
        rhs_into(t + dt, tmp, p, profile, k4)
        finite = True
        for i in range(n_states):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            if not (abs(x[i]) < DIVERGENCE_LIMIT):  # also catches NaN
                finite = False
        if not finite:
            return traj[:record], step, min_fz, lost
        if (step + 1) % record_stride == 0:
            traj[record] = x
            record += 1
    return traj[:record], n_steps, min_fz, lost
