"""A batched, damped Newton iteration for the loop blocks of generated models, and the limits
of every backend's form of it (Form)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ModelError


@dataclass(frozen=True)
class Form:
    """One form of Newton's method on a loop block's tears: how many iterations it takes at
    most, and the round-off below which an iteration that no longer gains a factor of 10 has
    converged. Each backend's iteration reads its limits here, so that no two disagree by a
    limit written twice."""
    iterations: int
    round_off: float = 1e-8


# on numpy (this module): damped by the residual's norm, a homotopy where that fails
PYTHON = Form(60)
# the native backend's, compiled into CasADi: full steps, `iterations` of them folded into one
# function; where they do not converge, PYTHON's solve is the one used (runtime/native)
COMPILED = Form(12)
# the FMU's C (compiler/fmi/fmi2.c.j2): damped by Deuflhard's monotonicity test, more and
# shorter steps (at 60 the servo drive's trial points failed in FMPy's CVode)
FMU = Form(100)

MAX_ITERATIONS = PYTHON.iterations
ROUND_OFF = PYTHON.round_off
STEP_TOLERANCE = 1e-15
# The error is relative (see _error). The iteration goes on to round-off: an integrator's error
# control sees the solution's noise in the derivatives, and a loose tolerance makes it crawl.
RESIDUAL_TOLERANCE = 1e-14

statistics = {"solves": 0, "iterations": 0}


def _as_array(values, n, batch):
    out = np.empty((n,) + batch)
    for i, v in enumerate(values):
        out[i] = v
    return out


def solve(system, start, names, block, place, t, absolute=0.0, floats=None):
    """Solve system(x) = 0 for the tear variables x, from `start`: by damped Newton, and where
    that fails (a saturating amplifier makes it jump between its branches), by a homotopy from
    the start point (see _homotopy). Raises ModelError naming the block, its variables, the
    time and what was tried."""
    try:
        return _newton(system, start, names, block, place, t, absolute, floats)
    except ModelError as failure:
        if not failure.message.startswith((f"loop block {block} ", f"loop block {block}: ")):
            raise  # not the iteration's own failure
        x, reached = _homotopy(system, start, names, block, place, t, absolute)
        if x is not None:
            return x
        raise ModelError(f"{failure.message}; tried damped Newton from the last solution, then "
                         f"a homotopy from it, which got {reached:.0%} of the way",
                         failure.place, failure.time, failure.member) from None


def solve_linear(system, start, names, block, place, t):
    """Solve a block whose residuals are affine in x: one Newton step from `start` is the
    solution, up to round-off. (An iteration would chase that round-off: where the residual is
    a small difference of large intermediate terms, such as the accelerations of bodies under
    large balanced forces, it cannot be measured against the residual's own terms.)"""
    x = np.array(start, dtype=float)
    statistics["solves"] += 1
    residual, jacobian, _ = system(_values(x))
    n = len(names)
    batch = np.broadcast_shapes(*(np.shape(a) for a in (*residual, *(j for row in jacobian
                                                                       for j in row), x[0])))
    if x.shape[1:] != batch:
        x = np.broadcast_to(x.reshape((n,) + (1,) * len(batch)) if x.ndim == 1 else x,
                            (n,) + batch).copy()
    r = _as_array(residual, n, batch)
    dx = _solve(_matrix(jacobian, n, batch), r, batch)
    if dx is None:
        _fail("the Jacobian of the block is singular", names, x, r, block, place, t)
    x = x - dx
    if not np.all(np.isfinite(x)):
        _fail("the iteration produced NaN", names, x, r, block, place, t)
    system(_values(x))  # the caller keeps the values of this last evaluation
    return x


HOMOTOPY_SOLVES = 60


def _homotopy(system, start, names, block, place, t, absolute):
    """The Newton homotopy H(x, s) = r(x) - (1 - s)*r(start) = 0, followed from s = 0 (where
    `start` solves it) to s = 1 (the block) in steps that grow while Newton converges and
    shrink where it does not: a path of roots that a wild Newton step would jump over. (x, 1)
    where it arrives, else (None, the s it reached)."""
    x = np.array(start, dtype=float)
    r0 = [np.asarray(v, dtype=float) for v in system(_values(x))[0]]
    s, step = 0.0, 0.1
    for _ in range(HOMOTOPY_SOLVES):
        target = min(1.0, s + step)

        def deformed(values, target=target):
            residual, jacobian, scales = system(values)
            shifted = [r - (1 - target) * r0_i for r, r0_i in zip(residual, r0)]
            if scales is not None:
                scales = [sc + (1 - target) * np.abs(r0_i) for sc, r0_i in zip(scales, r0)]
            return shifted, jacobian, scales

        try:
            x = _newton(deformed, x, names, block, place, t, absolute, None)
        except ModelError:
            step /= 4
            if step < 1e-4:
                return None, s
            continue
        s = target
        if s >= 1.0:
            return x, 1.0
        step = min(2 * step, 0.5)
    return None, s


def _newton(system, start, names, block, place, t, absolute=0.0, floats=None):
    """Solve system(x) = 0 for the tear variables x, from `start`, by damped Newton.

    `system(x)` returns (residuals, jacobian, scales): n residuals, an n x n nested sequence of
    partial derivatives, and for each residual the sum of the magnitudes of its terms (or None),
    each a float or an array of shape (batch,). The iteration has converged when every residual
    is below RESIDUAL_TOLERANCE times its scale (round-off of the terms that cancel), or when
    the Newton step is negligible against the variables (relative, plus `absolute`, for a
    caller that knows the variables' scale). Returns x, of shape (n,) or (n, batch).
    Raises ModelError naming the block, its variables and the time when it does not converge.
    """
    x = np.array(start, dtype=float)
    n = len(names)
    statistics["solves"] += 1
    if x.ndim == 1:
        # `floats`, where given, is the same system written with `math` for one member
        for variant in ((floats, system) if floats is not None else (system,)):
            solved = _solve_floats(variant, x.tolist(), names, block, place, t, absolute)
            if solved is not None:
                return np.array(solved)
    residual, jacobian, scales = system(_values(x))
    # np.broadcast takes at most 64 arguments: a system of 8 unknowns has 73
    batch = np.broadcast_shapes(*(np.shape(a) for a in (*residual, *(j for row in jacobian
                                                                       for j in row), x[0])))
    if x.shape[1:] != batch:
        x = np.broadcast_to(x.reshape((n,) + (1,) * len(batch)) if x.ndim == 1 else x,
                            (n,) + batch).copy()
        residual, jacobian, scales = system(_values(x))
    r = _as_array(residual, n, batch)
    error = _error(r, scales, _matrix(jacobian, n, batch), x, n, batch)
    if np.all(error <= RESIDUAL_TOLERANCE):
        return x
    J = _matrix(jacobian, n, batch)
    for _ in range(MAX_ITERATIONS):
        statistics["iterations"] += 1
        dx = _solve(J, r, batch)
        if dx is None:
            _fail("the Jacobian of the block is singular", names, x, r, block, place, t)
        # Damped where the step makes things worse, member by member; near the solution (where
        # only round-off is left to fight) the full Newton step is taken.
        length = np.ones(batch)
        for _halving in range(20):
            trial = x - length * dx
            residual, jacobian, scales = system(_values(trial))
            r_trial = _as_array(residual, n, batch)
            J_trial = _matrix(jacobian, n, batch)
            error_trial = _error(r_trial, scales, J_trial, trial, n, batch)
            good = np.isfinite(error_trial) & ((error_trial <= error * (1 + 1e-9))
                                               | (error <= 1e-6))
            if np.all(good):
                break
            length = np.where(good, length, length / 2)
        step = np.abs(trial - x)
        stalled = (error_trial <= ROUND_OFF) & (error_trial > error / 10)
        x, r, J, error = trial, r_trial, J_trial, error_trial
        if not np.all(np.isfinite(x)):
            _fail("the iteration produced NaN", names, x, r, block, place, t)
        if np.all((error <= RESIDUAL_TOLERANCE) | stalled
                  | np.all(step <= STEP_TOLERANCE * np.abs(x) + absolute, axis=0)):
            return x
    _fail(f"did not converge in {MAX_ITERATIONS} Newton iterations", names, x, r, block, place, t)


def _solve_floats(system, x, names, block, place, t, absolute):
    """The same iteration on Python floats, for a single member: numpy's overhead on 4 x 4
    systems costs more than the block itself. None if the block turns out to be batched."""
    first = _call(system, x)
    if first is None:
        return None
    residual, jacobian, scales = first
    error = _error_floats(residual, scales, jacobian, x)
    if error <= RESIDUAL_TOLERANCE:
        return x
    for _ in range(MAX_ITERATIONS):
        statistics["iterations"] += 1
        try:
            dx = np.linalg.solve(np.array(jacobian, dtype=float), np.array(residual, dtype=float))
        except np.linalg.LinAlgError:
            _fail("the Jacobian of the block is singular", names, x, residual, block, place, t)
        dx = dx.tolist()
        length = 1.0
        for _halving in range(20):
            trial = [a - length * d for a, d in zip(x, dx)]
            evaluated = _call(system, trial)
            if evaluated is not None:
                r_trial, j_trial, s_trial = evaluated
                e_trial = _error_floats(r_trial, s_trial, j_trial, trial)
                if math.isfinite(e_trial) and (e_trial <= error * (1 + 1e-9) or error <= 1e-6):
                    break
            length /= 2
        if evaluated is None:
            return None  # the float variant cannot go on here: the array code will say why
        stalled = ROUND_OFF >= e_trial > error / 10
        converged = all(abs(a - b) <= STEP_TOLERANCE * abs(a) + absolute
                        for a, b in zip(trial, x))
        x, residual, jacobian, error = trial, r_trial, j_trial, e_trial
        if not all(math.isfinite(v) for v in x):
            _fail("the iteration produced NaN", names, x, residual, block, place, t)
        if error <= RESIDUAL_TOLERANCE or stalled or converged:
            return x
    _fail(f"did not converge in {MAX_ITERATIONS} Newton iterations", names, x, residual, block,
          place, t)


def _call(system, x):
    """system(x) on floats, or None where the float code cannot give real numbers (math raises
    where numpy gives NaN, and a negative base to a fractional power is complex)."""
    try:
        residual, jacobian, scales = system(x)
    except (ArithmeticError, ValueError, TypeError):
        return None
    for v in (*residual, *(j for row in jacobian for j in row)):
        if isinstance(v, complex) or (isinstance(v, np.ndarray) and v.ndim):
            return None
    return residual, jacobian, scales


def _error_floats(residual, scales, jacobian, x) -> float:
    worst = 0.0
    for i, r in enumerate(residual):
        if r == 0:
            continue
        scale = sum(abs(j) * abs(v) for j, v in zip(jacobian[i], x))
        if scales is not None:
            scale += abs(scales[i])
        if not scale > 0:
            return math.inf
        worst = max(worst, abs(r) / scale)
    return worst if not math.isnan(worst) else math.inf


def _values(x):
    """The iteration variables as the generated code takes them: Python floats for a single
    member (much faster than numpy scalars), rows of the batch otherwise."""
    return x.tolist() if x.ndim == 1 else list(x)


def _matrix(jacobian, n, batch):
    J = np.empty((n, n) + batch)
    for i, row in enumerate(jacobian):
        for k, v in enumerate(row):
            J[i, k] = v
    return J


def _error(r, scales, J, x, n, batch):
    """The largest residual relative to its scale, per member: the scale of a residual is the
    magnitude of its own terms plus what a relative change of the iteration variables would
    change it by, so that the error is a backward error, free of units."""
    scale = np.einsum("ik...,k...->i...", np.abs(J), np.abs(x))
    if scales is not None:
        scale = scale + _as_array(scales, n, batch)
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.abs(r) / scale
    relative = np.where(r == 0, 0.0, relative)
    return np.max(relative, axis=0)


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
    residual = float(np.max(np.abs(r[:, worst]))) if r.size else float("nan")
    if isinstance(place, list):  # one place per residual: point at the worst one
        row = int(np.argmax(np.nan_to_num(np.abs(r[:, worst]), nan=np.inf))) if r.size else 0
        place = place[row] if place else None
    # a numbered block of the plan, or the start's or the steady state's problem, whose
    # callers go on with the sentence ("... Newton's method for the Jacobian ...")
    what = f"loop block {block}:" if isinstance(block, int) else f"loop block {block}"
    raise ModelError(f"{what} {why}: {values}; largest residual {residual:.3g}",
                     place, t, worst if x.shape[1] > 1 else None)
