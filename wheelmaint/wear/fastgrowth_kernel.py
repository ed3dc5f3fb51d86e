"""The numba kernels of the fast growth solver (:mod:`wheelmaint.wear.fastgrowth`): the right-hand side
with the wear depth per passage, its directional derivative (the tangent-linear equations, by central
differences of the one right-hand side) and the fixed-step run along the limit cycle that carries the
state, the tangent directions and the polygon's forcing together.

Reference: Dong, Y.; Cao, S. Lubricants 2024, 12, 313, doi:10.3390/lubricants12090313 (eqs. 16-19).
"""

from __future__ import annotations

import numpy as np

from .._jit import njit
from ..model.equations import rhs_into
from ..model.kernel import _stage_depth

__all__ = ["_f", "_tangent", "_run"]


@njit
def _f(t, x, p, profile, out):
    """dx/dt into ``out``; returns the wear depth per passage (eqs. 16-19) as the kernel books it,
    unscaled here (the orbit's parameters carry wear_scale 1) [m]."""
    _, fy, vry = rhs_into(t, x, p, profile, out)
    return _stage_depth(fy, vry, p)


@njit
def _tangent(t, x, y, p, zero, q_plus, q_minus, q_step, forced, scale, out, work_a, work_b, xa, xb):
    """Directional derivative of (f, depth) at (t, x) along state direction y (and, when
    ``forced``, the profile direction q given as +-q_step q): writes J y (+ B q) into ``out`` and
    returns d(depth)."""
    norm = 0.0
    for i in range(x.shape[0]):
        a = abs(y[i]) / scale[i]
        if a > norm:
            norm = a
    dd = 0.0
    for i in range(x.shape[0]):
        out[i] = 0.0
    if norm > 0.0:
        eps = 1e-7 / norm
        for i in range(x.shape[0]):
            xa[i] = x[i] + eps * y[i]
            xb[i] = x[i] - eps * y[i]
        da = _f(t, xa, p, zero, work_a)
        db = _f(t, xb, p, zero, work_b)
        for i in range(x.shape[0]):
            out[i] = (work_a[i] - work_b[i]) / (2.0 * eps)
        dd = (da - db) / (2.0 * eps)
    if forced:
        da = _f(t, x, p, q_plus, work_a)
        db = _f(t, x, p, q_minus, work_b)
        for i in range(x.shape[0]):
            out[i] += (work_a[i] - work_b[i]) / (2.0 * q_step)
        dd += (da - db) / (2.0 * q_step)
    return dd


@njit
def _run(x0, y0, dt, n_steps, p, zero, q_plus, q_minus, q_step, forced_columns, scale):
    """RK4 over ``n_steps`` of the orbit from x0 with tangent columns y0 (n_states x n_cols).

    Column j is forced by profile direction ``q_plus[j] / q_step`` when ``forced_columns[j]``.
    Returns (x at the end, columns at the end, depth at each step point (n_steps + 1),
    d(depth) of each column at each step point (n_steps + 1, n_cols)).
    """
    n = x0.shape[0]
    n_cols = y0.shape[1]
    x = x0.copy()
    y = y0.copy()
    depth = np.empty(n_steps + 1)
    ddepth = np.empty((n_steps + 1, n_cols))
    kx = np.empty((4, n))
    ky = np.empty((4, n, n_cols))
    xs = np.empty(n)
    ys = np.empty((n, n_cols))
    col = np.empty(n)
    out = np.empty(n)
    work_a = np.empty(n)
    work_b = np.empty(n)
    xa = np.empty(n)
    xb = np.empty(n)
    stage_c = (0.0, 0.5, 0.5, 1.0)
    for step in range(n_steps + 1):
        t = step * dt
        for s in range(4):
            ts = t + stage_c[s] * dt
            if s == 0:
                for i in range(n):
                    xs[i] = x[i]
                    for j in range(n_cols):
                        ys[i, j] = y[i, j]
            else:
                h = stage_c[s] * dt
                for i in range(n):
                    xs[i] = x[i] + h * kx[s - 1, i]
                    for j in range(n_cols):
                        ys[i, j] = y[i, j] + h * ky[s - 1, i, j]
            d = _f(ts, xs, p, zero, out)
            for i in range(n):
                kx[s, i] = out[i]
            for j in range(n_cols):
                for i in range(n):
                    col[i] = ys[i, j]
                dd = _tangent(
                    ts, xs, col, p, zero, q_plus[j], q_minus[j], q_step, forced_columns[j], scale,
                    out, work_a, work_b, xa, xb,
                )  # fmt: skip
                for i in range(n):
                    ky[s, i, j] = out[i]
                if s == 0:
                    ddepth[step, j] = dd
            if s == 0:
                depth[step] = d
                if step == n_steps:
                    break
        if step == n_steps:
            break
        for i in range(n):
            x[i] += dt / 6.0 * (kx[0, i] + 2.0 * kx[1, i] + 2.0 * kx[2, i] + kx[3, i])
            for j in range(n_cols):
                y[i, j] += dt / 6.0 * (ky[0, i, j] + 2.0 * ky[1, i, j] + 2.0 * ky[2, i, j] + ky[3, i, j])
    return x, y, depth, ddepth
