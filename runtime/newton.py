"""A batched, damped Newton iteration for the loop blocks of generated models."""

from __future__ import annotations

import numpy as np

from .errors import ModelError

MAX_ITERATIONS = 60
STEP_TOLERANCE = 1e-10

statistics = {"solves": 0, "iterations": 0}


def _as_array(values, n, batch):
    out = np.empty((n,) + batch)
    for i, v in enumerate(values):
        out[i] = v
    return out


def newton(system, start, names, block, place, t):
    """Solve system(x) = 0 for the tear variables x, from `start`.

    `system(x)` returns (residuals, jacobian): a sequence of n residuals and an n x n nested
    sequence of partial derivatives, each a float or an array of shape (batch,). Returns x as an
    array of shape (n,) or (n, batch). Raises ModelError naming the block, its variables and the
    time when it does not converge.
    """
    x = np.array(start, dtype=float)
    n = len(names)
    statistics["solves"] += 1
    residual, jacobian = system(list(x))
    batch = np.broadcast(*residual, *[j for row in jacobian for j in row], x[0]).shape
    if x.shape[1:] != batch:
        x = np.broadcast_to(x.reshape((n,) + (1,) * len(batch)) if x.ndim == 1 else x,
                            (n,) + batch).copy()
        residual, jacobian = system(list(x))
    r = _as_array(residual, n, batch)
    norm = _norm(r)
    for _ in range(MAX_ITERATIONS):
        statistics["iterations"] += 1
        J = np.empty((n, n) + batch)
        for i, row in enumerate(jacobian):
            for k, v in enumerate(row):
                J[i, k] = v
        dx = _solve(J, r, batch)
        if dx is None:
            _fail("the Jacobian of the block is singular", names, x, r, block, place, t)
        scale = 1.0
        for _halving in range(12):
            trial = x - scale * dx
            residual, jacobian = system(list(trial))
            r_trial = _as_array(residual, n, batch)
            norm_trial = _norm(r_trial)
            if np.all(np.isfinite(norm_trial)) and np.all(norm_trial <= norm * (1 + 1e-12) + 1e-300):
                break
            scale /= 2
        else:
            trial = x - scale * dx
        step = np.abs(trial - x)
        x, r, norm = trial, r_trial, norm_trial
        if np.all(step <= STEP_TOLERANCE * (np.abs(x) + 1e-30)) or np.all(norm == 0):
            if not np.all(np.isfinite(x)):
                _fail("the iteration produced NaN", names, x, r, block, place, t)
            return x
    _fail(f"did not converge in {MAX_ITERATIONS} Newton iterations", names, x, r, block, place, t)


def _norm(r):
    return np.max(np.abs(r), axis=0)


def _solve(J, r, batch):
    try:
        if not batch:
            return np.linalg.solve(J, r)
        Jb = np.moveaxis(J, (0, 1), (-2, -1))
        rb = np.moveaxis(r, 0, -1)[..., None]
        return np.moveaxis(np.linalg.solve(Jb, rb)[..., 0], -1, 0)
    except np.linalg.LinAlgError:
        return None


def _fail(why, names, x, r, block, place, t):
    x = np.atleast_2d(np.asarray(x, dtype=float).reshape(len(names), -1))
    r = np.asarray(r, dtype=float).reshape(len(names), -1)
    worst = int(np.argmax(np.nanmax(np.abs(np.nan_to_num(r, nan=np.inf)), axis=0))) if r.size else 0
    values = ", ".join(f"{n} = {x[i, worst]:.6g}" for i, n in enumerate(names))
    residual = float(np.nanmax(np.abs(r[:, worst]))) if r.size else float("nan")
    member = f" (member {worst} of the batch)" if x.shape[1] > 1 else ""
    raise ModelError(
        f"loop block {block} {why}{member}: {values}; largest residual {residual:.3g}",
        place, t,
    )
