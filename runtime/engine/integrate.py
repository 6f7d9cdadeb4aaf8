"""Integrators. Fixed-step `euler` and `rk4` run the whole batch as arrays; the adaptive and
implicit methods step through scipy's solvers (RK45, BDF, Radau, LSODA) with the batch as one
system whose Jacobian is block-diagonal (member by member). Both land exactly on every output time and every corner of
the inputs, so no corner of a ramp is stepped over."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError
from ..limits import how_many, limit

FIXED = ("euler", "rk4")  # the fixed-step methods
SCIPY_METHODS = {"rk45": "RK45", "bdf": "BDF", "radau": "Radau", "lsoda": "LSODA"}

statistics = {"evaluations": 0, "steps": 0, "jacobians": 0}


def integrate(rhs, x0, times, corners, method, step=None, rtol=1e-6, atol=1e-9, progress=None,
              jacobian=None, pattern=None):
    """x at each of `times` (the first is the start), as an array (len(times), n, batch).

    `rhs(t, x)` gives der(x) for x of shape (n, batch) as an array of the same shape;
    `jacobian(t, x)`, where given, d der(x)/dx as {(i, j): entry} (the entries not 0, each a
    float or an array (batch,)), for the implicit methods (without it they take differences,
    of the columns `pattern` says are independent where it is given: a scipy sparse matrix of
    the entries of d der(x)/dx that may not be 0).
    """
    x0 = np.array(x0, dtype=float)
    if x0.shape[0] == 0:  # no states: only the outputs change, with the time
        return np.zeros((len(times),) + x0.shape)
    if method in FIXED:
        return _fixed(rhs, x0, times, corners, method, step, progress)
    return _adaptive(rhs, x0, times, corners, SCIPY_METHODS[method], step, rtol, atol, progress,
                     jacobian, pattern)


def corner_clusters(corners, start: float, stop: float) -> list[tuple[float, float]]:
    """The corners inside (start, stop) as (first, last) of the groups closer together than
    round-off (two periodic sources meeting at 1.5 and 1.5000000000000002): a segment of
    1e-16 s between them is no step an adaptive integrator can take, so one segment ends
    before the first and the next starts on the last."""
    tolerance = 1e-12 * (stop - start) + 1e-15
    out: list[list[float]] = []
    for c in sorted(set(corners)):
        if not start + tolerance < c < stop - tolerance:
            continue
        if out and c - out[-1][1] <= tolerance:
            out[-1][1] = c
        else:
            out.append([c, c])
    return [(lo, hi) for lo, hi in out]


def fixed_points(times, corners, h) -> np.ndarray:
    """Where the fixed-step methods step: every `step` from the start, the output times and
    the corners."""
    start, stop = times[0], times[-1]
    n_steps = int(np.ceil((stop - start) / h - 1e-9))
    grid = start + h * np.arange(n_steps + 1)
    return np.unique(np.concatenate([grid[grid < stop], times,
                                     [c for c in corners if start < c < stop]]))


def _fixed(rhs, x, times, corners, method, h, progress):
    points = fixed_points(times, corners, h)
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
            k4 = rhs(np.nextafter(b, a), x + dt * k3)  # the left limit at a corner
            x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            statistics["evaluations"] += 4
        statistics["steps"] += 1
        i = want.get(float(b))
        if i is not None:
            out[i] = x
            if progress is not None:
                progress(b)
    return out


def _adaptive(rhs, x0, times, corners, method, max_step, rtol, atol, progress, jacobian,
              pattern):
    n, batch = x0.shape
    start, stop = times[0], times[-1]
    clusters = corner_clusters(corners, start, stop)
    segments = list(zip([start] + [hi for _, hi in clusters],
                        [lo for lo, _ in clusters] + [stop]))

    def fun(t, y):
        statistics["evaluations"] += 1
        return rhs(t, y.reshape(batch, n).T).T.ravel()

    # scipy measures the error by an RMS norm over the whole vector: in a batch, one member's
    # error would be diluted by the others. Scaled so, every member meets the tolerances.
    shrink = 1.0 / np.sqrt(batch)
    options = {"rtol": rtol * shrink, "atol": atol * shrink}
    sparse = method in ("BDF", "Radau") and pattern is not None
    if method in ("BDF", "Radau") and (batch > 1 or sparse):
        from scipy.sparse import block_diag  # deferred: only a batch's Jacobian needs scipy

        options["jac_sparsity"] = block_diag([pattern if sparse else np.ones((n, n))] * batch,
                                             format="csc")
    elif method == "LSODA" and batch > 1:
        options["lband"] = options["uband"] = n - 1
    if jacobian is not None and method != "RK45":
        options["jac"] = _jacobian_for(jacobian, method, n, batch)
        options.pop("jac_sparsity", None)
    spacing = np.min(np.diff(times)) if len(times) > 1 else stop - start

    out = np.empty((len(times), n, batch))
    out[0] = x0
    y = x0.T.ravel()
    for (a, b), (_, after) in zip(segments, segments[1:] + [(stop, stop)]):
        rows = np.nonzero((times > a) & (times <= b))[0]
        y = _segment(_left_of(fun, a, b), method, a, b, y, times, rows, out,
                     max_step or np.inf, 1e-4 * min(spacing, b - a), options, progress)
        out[(times > b) & (times <= after)] = y.reshape(batch, n).T  # inside a cluster
    return out


def check_dense(what: str, n: int, batch: int, ways: str, place=None) -> None:
    """`what` (a setting as written) that would take a dense Jacobian of differences (a block
    of n x n a member) beyond the limit of its bytes stops before it starts, saying the `ways`
    around it."""
    bytes_ = 8.0 * n ** 2 * batch
    if bytes_ > limit("DENSE_JACOBIAN_BYTES"):
        raise ModelError(
            f"{what} on the Python backend would take a dense Jacobian of {how_many(n)} "
            f"states{f' for each of {batch} members' if batch > 1 else ''}, "
            f"{bytes_ / 2 ** 30:,.1f} GiB, where the limit is "
            f"{how_many(limit('DENSE_JACOBIAN_BYTES'))} bytes (the environment variable "
            f"POLESYNTH_MAX_DENSE_JACOBIAN_BYTES raises it): {ways}", place)


# what an implicit method past the dense Jacobian's limit may do instead
IMPLICIT_WAYS = ("run it on the native backend, or with method = bdf where the model's arrays "
                 "are kept whole (the Jacobian's pattern is then known), or with an explicit "
                 "method")


class _Progress:
    """A solver that takes steps so small that it would need 1e14 of them to reach the end of
    its segment makes no progress: the run stops, with the time it reached, instead of
    stepping on for hours (a model too stiff, a parameter far out of range)."""

    STEPS = 10_000

    def __init__(self, a: float, b: float):
        self.a, self.b, self.steps, self.since = a, b, 0, a

    def step(self, t: float) -> None:
        self.steps += 1
        if self.steps % self.STEPS:
            return
        if t - self.since < 1e-10 * (self.b - self.a):
            raise ModelError(f"the integrator makes no progress at t = {t:.6g} s: its last "
                             f"{self.STEPS:,} steps advanced the time by {t - self.since:.3g} s, "
                             f"with {self.b - t:.6g} s to go to {self.b:.6g} s; the model is too "
                             "stiff there, or a parameter is far out of its range")
        self.since = t


def _left_of(fun, a: float, b: float):
    """fun on the segment from a to b: at b itself with the time one step of round-off before
    it, so that a source that jumps at the corner b (right-continuous) still has its value from
    before the jump in the last stage of the last step; the next segment starts on the new one."""
    left = np.nextafter(b, a)

    def on_segment(t, y):
        return fun(t if t < left else left, y)

    return on_segment


def jacobian_matrix(entries, n: int, members: int) -> np.ndarray:
    """d der(x)/dx as an array (n, n, members), from its entries that are not 0."""
    matrix = np.zeros((n, n, members))
    for (i, j), entry in entries.items():
        matrix[i, j] = entry
    return matrix


def _jacobian_for(jacobian, method, n, batch):
    """d der/dy of the whole batch in the form each solver takes: dense for one member; for
    several, block-diagonal sparse (BDF, Radau) or packed banded (LSODA, bands n - 1)."""
    from scipy.sparse import bsr_matrix  # deferred: only a batch's Jacobian needs scipy

    def dense_blocks(t, y):
        statistics["jacobians"] += 1
        return jacobian_matrix(jacobian(t, y.reshape(batch, n).T), n, batch)

    if batch == 1:
        return lambda t, y: dense_blocks(t, y)[:, :, 0]
    if method == "LSODA":
        def banded(t, y):
            blocks = dense_blocks(t, y)
            packed = np.zeros((2 * n - 1, n * batch))
            for i in range(n):
                for j in range(n):
                    packed[n - 1 + i - j, j::n] = blocks[i, j]
            return packed
        return banded
    structure = (np.arange(batch), np.arange(batch + 1))
    return lambda t, y: bsr_matrix((dense_blocks(t, y).transpose(2, 0, 1), *structure),
                                   shape=(n * batch, n * batch))


def _segment(fun, method, a, b, y, times, rows, out, max_step, resolution, options, progress):
    """Integrate from a to b, filling out[rows] at times[rows]; the state at b.

    A trial step may go where the model does not hold (a nozzle gap below zero, a loop without
    solution) although the solution does not. Then the integration restarts from the last state
    where the model held, with steps of at most an eighth of the way to the failure, checking
    the model at every accepted state, until it passes the failure (then long steps again) or
    has pinned it down to `resolution`: then the model's own error stops the run at its time."""
    import scipy.integrate  # deferred: 0.5 s to import, and only a run needs it

    solver_class = getattr(scipy.integrate, method)
    batch_shape = out.shape[1:]
    row_times = times[rows]
    filled = 0  # rows[:filled] are written
    t, bad = a, None  # bad: the earliest time the model is known to fail, while in trouble
    # States accepted since the last one known to hold (the first): a solver evaluates the model
    # only at its trial points, so the state it accepted last may itself be outside the model.
    accepted = [(t, y)]
    while t < b:
        limit = max_step if bad is None else min(max_step, (bad - t) / 8, b - t)
        first = {} if bad is None else {"first_step": limit}  # no trial beyond the limit
        solver = None
        try:
            solver = solver_class(fun, t, y, b, max_step=limit, **first, **options)
            accepted = [(t, y)]
            watch = _Progress(a, b)
            while solver.status == "running":
                message = solver.step()
                if solver.status == "failed":
                    break
                statistics["steps"] += 1
                watch.step(solver.t)
                if bad is not None:
                    fun(solver.t, solver.y)
                if filled < len(rows) and row_times[filled] <= solver.t:
                    dense = solver.dense_output()
                    while filled < len(rows) and row_times[filled] <= solver.t:
                        at = row_times[filled]
                        state = solver.y if at == solver.t else dense(at)
                        out[rows[filled]] = state.reshape(batch_shape[::-1]).T  # members: rows
                        filled += 1
                        if progress is not None:
                            progress(at)
                t, y = solver.t, solver.y
                accepted.append((t, y))
                if len(accepted) > 32:
                    del accepted[1]
                if bad is not None and t > bad:
                    bad = None
                    break  # past the trouble: long steps again
        except ModelError as exc:
            if exc.time is None:
                raise
            if solver is None and exc.time <= t:  # the state restarted from does not hold
                accepted.pop()
                if not accepted:
                    raise
            t, y = accepted[-1]
            if exc.time - t <= resolution:
                raise
            bad = exc.time if bad is None else min(bad, exc.time)
            filled = int(np.searchsorted(row_times, t, side="right"))
            continue
        if solver.status == "failed":
            raise ModelError(f"the integrator ({method}) failed: {message}", None, solver.t)
    return y
