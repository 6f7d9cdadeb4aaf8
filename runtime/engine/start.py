"""Where a run starts: the start problem (the states its start equations determine) and the
steady state (der(x) = 0, with the states that feed nothing held where the others cannot stand
still otherwise), both by the runtime's Newton method."""

from __future__ import annotations

import numpy as np

from .. import newton
from ..errors import ModelError
from . import integrate
from .sparse_steady import sparse_steady


def free_states(rhs, x0, t, jacobian=None) -> list[int]:
    """The states that no derivative but their own chain's depends on (a shaft's angle, a
    position under speed control): held where an analysis looks for a steady state, since
    they need not stand still for the others to. Found on the Jacobian at x0 (else finite
    differences), iteratively: a state that feeds only held ones is held too. With the
    model's Jacobian, a dependence is structural: an entry that is 0 at x0 only (d(x^2)/dx at
    x = 0) still counts."""
    n = x0.shape[0]
    f0 = np.ravel(rhs(t, x0))
    if jacobian is not None:
        matrix = np.zeros((n, n))
        for i, j in jacobian(t, x0):
            matrix[i, j] = 1.0
    else:
        matrix = np.empty((n, n))
        for j in range(n):
            h = 1e-7 * max(abs(float(x0[j, 0])), 1e-8)
            shifted = x0.copy()
            shifted[j] += h
            matrix[:, j] = (np.ravel(rhs(t, shifted)) - f0) / h
    keep = set(range(n))
    while True:
        held = [j for j in sorted(keep) if not any(matrix[i, j] != 0 for i in keep if i != j)
                and matrix[j, j] == 0]
        if not held:
            return sorted(set(range(n)) - keep)
        keep -= set(held)


def steady_state(rhs, x0, t, names, atol, jacobian=None, hold=(), places=None, pattern=None):
    """Solve der(x) = 0 for the states, from x0, by Newton with the model's Jacobian of the
    derivatives (else finite differences: on `pattern`, the entries of the Jacobian that may
    not be 0, where it is given); the states of `hold` (indices) keep their values,
    and their derivatives need not be 0. A state has settled when its Newton step is below a
    thousandth of the integrator's `atol`: states that are 0 at rest (velocities) give no
    relative scale of their own. `places` (state -> where its derivative is computed) lets a
    failure point at the equations that keep the states from settling."""
    if jacobian is None and pattern is not None and not hold:
        return sparse_steady(rhs, x0, t, names, atol, pattern)
    if jacobian is None:
        integrate.check_dense("`init = steady`", x0.shape[0], x0.shape[1],
                              "run it with the model's arrays kept whole (the Jacobian's "
                              "pattern is then known)")
    if hold:
        free = [k for k in range(x0.shape[0]) if k not in set(hold)]
        full = np.array(x0, dtype=float)
        if not free:
            return full

        def whole(xs):
            xs = np.asarray(xs, dtype=float)
            out = np.empty((len(full),) + xs.shape[1:])
            out[...] = full[:, 0].reshape((len(full),) + (1,) * (xs.ndim - 1))
            out[free] = xs
            return out

        def reduced(t_, xs):
            return rhs(t_, whole(xs))[free]

        def reduced_jacobian(t_, xs):
            return {(free.index(i), free.index(j)): v
                    for (i, j), v in jacobian(t_, whole(xs)).items() if i in free and j in free}

        solved = steady_state(reduced, full[free], t, [names[k] for k in free], atol,
                              reduced_jacobian if jacobian is not None else None, (), places)
        full[free] = solved
        return full
    n = x0.shape[0]
    scale = np.maximum(np.abs(x0), 1e-8)

    def differences(x, f0):
        columns = [[None] * n for _ in range(n)]
        for j in range(n):
            h = 1e-7 * np.maximum(np.abs(x[j]), scale[j])
            shifted = x.copy()
            shifted[j] = x[j] + h
            column = (rhs(t, shifted) - f0) / h
            for i in range(n):
                columns[i][j] = column[i]
        return columns

    def system(x):
        x = np.asarray(x, dtype=float)
        f0 = rhs(t, x)
        if jacobian is None:
            return list(f0), differences(x, f0), None
        return list(f0), integrate.jacobian_matrix(jacobian(t, x), n, x.shape[1]), None

    try:
        return newton.solve(system, x0, list(names), "steady state", None, t, 1e-3 * atol)
    except ModelError as exc:
        if not exc.message.startswith("loop block steady state"):
            raise  # the model's own complaint, at its place
        why = exc.message.replace("loop block steady state ", "")
        raise ModelError("init = steady: no steady state found: Newton's method "
                         + ("failed: " if why.startswith("the ") else "") + why
                         + _unsettled(system, x0, names, places or {}), None, t,
                         exc.member) from None


def _unsettled(system, x0, names, places) -> str:
    """What keeps the states from settling, where the start shows it: a derivative that no
    state moves (its row of the Jacobian is 0) and that is not 0 (a speed driven by a constant
    torque, an angle turning at a held speed); else the derivatives farthest from 0."""
    x = np.asarray(x0, dtype=float)
    f, jacobian, _ = system(x)
    f = np.array([float(np.ravel(v)[0]) for v in f])
    rows = np.array([[float(np.ravel(v)[0]) for v in row] for row in jacobian])
    stuck = [i for i in range(len(f)) if f[i] != 0 and not np.any(rows[i])]

    def said(i) -> str:
        place = places.get(names[i])
        where = f" (its equation at {place[0]}:{place[1]})" if place else ""
        return f"der({names[i]}) = {f[i]:.6g}{where}"

    if stuck:
        said_all = ", ".join(said(i) for i in stuck[:4])
        return (f"; no state moves {said_all} (its derivative depends on no state), so "
                f"{'it does' if len(stuck) == 1 else 'they do'} not settle")
    order = [i for i in np.argsort(-np.abs(f)) if f[i] != 0][:3]
    if not order:
        return ""
    return "; the derivatives farthest from 0 at the start: " + ", ".join(map(said, order))


def start_state(model, evaluate, x0, t, rtol, atol):
    """The states at the start: the free ones (model.START_FREE) solved by Newton for the start
    equations that determine them (model.START_ROWS), with the model's derivatives of the start
    equations by the states (else differences); then every start equation checked within the
    run's tolerances: one that does not hold over-determines the start."""
    free, rows = list(model.START_FREE), list(model.START_ROWS)
    x0 = np.array(x0, dtype=float)

    def residuals(x):
        r, jac, scales = evaluate(t, x, "start")
        return r, jac, scales

    if free:
        def system(z):
            x = x0.copy()
            x[free] = np.asarray(z, dtype=float).reshape((len(free),) + x0.shape[1:])
            r, jac, scales = residuals(x)
            if jac is None:
                jac = _start_differences(residuals, x, free, rows, r)
            J = [[jac.get((k, j), 0.0) for j in free] for k in rows]
            return [r[k] for k in rows], J, [scales[k] for k in rows]

        names = [model.STATES[j] for j in free]
        try:
            z = newton.solve(system, x0[free], names, "start", None, t, 1e-3 * atol)
        except ModelError as exc:
            if not exc.message.startswith("loop block start"):
                raise
            text, place = model.START_EQUATIONS[rows[0]]
            raise ModelError("the start problem has no solution: Newton's method for "
                             + exc.message.replace("loop block start ", ""), place, t,
                             exc.member) from None
        x0[free] = np.asarray(z).reshape((len(free),) + x0.shape[1:])
    r, _, scales = residuals(x0)
    for k, (text, place) in enumerate(model.START_EQUATIONS):
        if k in rows:
            continue
        off = np.abs(np.asarray(r[k], dtype=float))
        if np.any(off > atol + rtol * np.abs(np.asarray(scales[k], dtype=float))):
            member = int(np.argmax(off)) if np.ndim(off) else None
            raise ModelError(
                f"the start is over-determined and inconsistent: {text} does not hold with the "
                f"other start values ({float(np.max(off)):.3g} off)",
                place, t, member)
    return x0


def _start_differences(residuals, x, free, rows, r0):
    out = {}
    for j in free:
        h = 1e-7 * np.maximum(np.abs(x[j]), 1e-3)
        shifted = x.copy()
        shifted[j] = x[j] + h
        r1 = residuals(shifted)[0]
        for k in rows:
            out[(k, j)] = (np.asarray(r1[k]) - np.asarray(r0[k])) / h
    return out
