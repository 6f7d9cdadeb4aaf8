"""Integrators. Fixed-step `euler` and `rk4` run the whole batch as arrays; the adaptive and
implicit methods go through scipy's solve_ivp with the batch as one system whose Jacobian is
block-diagonal (member by member). Both land exactly on every output time and every corner of
the inputs, so no corner of a ramp is stepped over."""

from __future__ import annotations

import numpy as np

from .errors import ModelError

SCIPY_METHODS = {"rk45": "RK45", "bdf": "BDF", "radau": "Radau", "lsoda": "LSODA"}

statistics = {"evaluations": 0, "steps": 0}


def integrate(rhs, x0, times, corners, method, step=None, rtol=1e-6, atol=1e-9, progress=None):
    """x at each of `times` (the first is the start), as an array (len(times), n, batch).

    `rhs(t, x)` gives der(x) for x of shape (n, batch) as an array of the same shape.
    """
    x0 = np.array(x0, dtype=float)
    if x0.shape[0] == 0:  # no states: only the outputs change, with the time
        return np.zeros((len(times),) + x0.shape)
    if method in ("euler", "rk4"):
        return _fixed(rhs, x0, times, corners, method, step, progress)
    return _adaptive(rhs, x0, times, corners, SCIPY_METHODS[method], step, rtol, atol, progress)


def _fixed(rhs, x, times, corners, method, h, progress):
    start, stop = times[0], times[-1]
    n_steps = int(np.ceil((stop - start) / h - 1e-9))
    grid = start + h * np.arange(n_steps + 1)
    points = np.unique(np.concatenate([grid[grid < stop], times,
                                       [c for c in corners if start < c < stop]]))
    out = np.empty((len(times),) + x.shape)
    out[0] = x
    want = {float(t): i for i, t in enumerate(times)}
    for a, b in zip(points[:-1], points[1:]):
        dt = b - a
        if method == "euler":
            x = x + dt * rhs(a, x)
            statistics["evaluations"] += 1
        else:
            k1 = rhs(a, x)
            k2 = rhs(a + dt / 2, x + dt / 2 * k1)
            k3 = rhs(a + dt / 2, x + dt / 2 * k2)
            k4 = rhs(b, x + dt * k3)
            x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            statistics["evaluations"] += 4
        statistics["steps"] += 1
        i = want.get(float(b))
        if i is not None:
            out[i] = x
            if progress is not None:
                progress(b)
    return out


def _adaptive(rhs, x0, times, corners, method, max_step, rtol, atol, progress):
    from scipy.integrate import solve_ivp

    n, batch = x0.shape
    start, stop = times[0], times[-1]
    edges = [start] + sorted(c for c in set(corners) if start < c < stop) + [stop]

    def fun(t, y):
        statistics["evaluations"] += 1
        return rhs(t, y.reshape(batch, n).T).T.ravel()

    # solve_ivp measures the error by an RMS norm over the whole vector: in a batch, one member's
    # error would be diluted by the others. Scaled so, every member meets the tolerances.
    shrink = 1.0 / np.sqrt(batch)
    options = {"rtol": rtol * shrink, "atol": atol * shrink}
    if max_step:
        options["max_step"] = max_step
    if method in ("BDF", "Radau") and batch > 1:
        from scipy.sparse import block_diag

        options["jac_sparsity"] = block_diag([np.ones((n, n))] * batch)
    elif method == "LSODA" and batch > 1:
        options["lband"] = options["uband"] = n - 1

    out = np.empty((len(times), n, batch))
    out[0] = x0
    y = x0.T.ravel()
    for a, b in zip(edges[:-1], edges[1:]):
        if b <= a:
            continue
        rows = np.nonzero((times > a) & (times <= b))[0]
        t_eval = np.unique(np.append(times[rows], b))
        result = solve_ivp(fun, (a, b), y, method=method, t_eval=t_eval, **options)
        statistics["steps"] += int(result.t.size)
        if result.status < 0 or result.t.size != t_eval.size:
            where = result.t[-1] if result.t.size else a
            raise ModelError(f"the integrator ({method}) failed: {result.message}", None, where)
        states = result.y.T.reshape(-1, batch, n).transpose(0, 2, 1)
        position = np.searchsorted(t_eval, times[rows])
        out[rows] = states[position]
        y = result.y[:, -1]
        if progress is not None:
            progress(b)
    return out
