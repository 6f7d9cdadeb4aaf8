"""Running a model on the native backend: every member from its start, segment by segment
between the corners (SUNDIALS) or in fixed steps (compiled), the tears where a run starts solved
by compiled Newton (else by the Python backend's), recording and assertions at every sample in
one call.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from ..engine.integrate import FIXED, fixed_points
from ..errors import ModelError
from . import integrators
from .functions import CHAINED, CONSISTENT, STEPS, Native, evaluate
from .trace import bound_env


class IntegratorFailed(ModelError):
    """SUNDIALS gave up on a segment; the Python backend, run instead, locates the trouble."""


def simulate(native: Native, model, python, p: dict, s, times, corners, x0, batch: int,
             progress=None):
    """Integrate every member from the states x0 (n, batch) over `times`, segment by segment
    between the corners: (the recorded values (values, samples, members), the states (samples,
    n, members)), the assertions checked at every sample. The tears where the run starts, and
    where a source jumps at a corner, are solved by compiled Newton where its full steps
    converge, else by the Python model's own solve (damped Newton and homotopy), so that IDAS
    starts consistent; elsewhere they come from the segment before. `python` is the Python
    model bound to p (bind() checked the assertions on the parameters)."""
    env = bound_env(python)
    n = len(native.states)
    x = np.array(x0, dtype=float).reshape(n, batch)
    P = np.vstack([native.parameter_rows(env, batch), x[native.discrete]])
    identifiers = {name: ident for ident, name in model.NAMES.items()}
    tears = [identifiers[name] for name in native.tear_names]
    as_input = (lambda x: x[:, 0].tolist()) if batch == 1 else (lambda x: x)

    members: dict = {}

    def member_tears(j, t, x):
        """The tears of member j alone at (t, x), by the Python backend."""
        if j not in members:
            members[j] = model.bind({name: (np.ravel(v)[j] if np.ndim(v) else v)
                                     for name, v in p.items()})
        values = members[j](t, list(x), "all")
        return np.array([float(np.ravel(values[i])[0]) for i in tears])

    def consistent_tears(t, x, guess, cap):
        """The tears at (t, x) from the guess (None: the blocks' start values)."""
        if not tears:
            return np.zeros((0, batch))
        guess = _start_tears(native, env, batch) if guess is None else guess
        if guess is not None:
            solved_tears, solved = evaluate(native.tear_solver(batch), t, x, guess,
                                            np.vstack([P, np.full((1, batch), cap)]))
            if np.all(solved):
                return solved_tears.reshape(-1, batch)
        if batch <= 8:  # on floats, member by member: numpy costs more on arrays that small
            return np.array([member_tears(j, t, x[:, j]) for j in range(batch)]).T
        values = python(t, as_input(x), "all")
        return np.array([np.broadcast_to(np.asarray(values[i], dtype=float), (batch,))
                         for i in tears])

    start, stop = float(times[0]), float(times[-1])
    if s.method in FIXED:
        X, Z = _fixed_steps(native, s, times, corners, x, consistent_tears(start, x, None, stop),
                            P, batch, progress)
    else:
        X, Z = _segments(native, s, times, corners, x, P, batch, progress, consistent_tears)
    # the recorded values and the assertions of every sample of every member in one call;
    # where IDAS's tears do not solve their block, they are solved first
    count = len(times)
    T = np.tile(times, batch)[None, :]
    columns = lambda A: A.transpose(1, 2, 0).reshape(A.shape[1], batch * count)  # noqa: E731
    PP = np.vstack([P, np.full((1, batch), stop)])
    tol = [s.rtol, s.atol]
    if s.method in FIXED and tears:
        # a fixed step's tears are those of its last stage, at a state short of the step's
        # end: solved again at the recorded states
        Z = tears_solved(native, T.ravel(), columns(X), columns(Z), np.repeat(PP, count, axis=1),
                         s.method).reshape(-1, batch, count).transpose(2, 0, 1)
    close, values, held = evaluate(native.over_members(count, batch), T, columns(X),
                                   columns(Z), PP, tol)
    bad = np.flatnonzero(close.ravel() == 0)
    if bad.size:
        j, k = np.divmod(bad, count)
        values[:, bad], held[:, bad] = repair(
            native, times[k], X[k, :, j].T, Z[k, :, j].T, PP[:, j],
            lambda i: member_tears(int(j[i]), float(times[k[i]]), X[k[i], :, j[i]]))
    values = values.reshape(-1, batch, count).transpose(0, 2, 1)  # (values, samples, members)
    if native.checks:
        check_assertions(native, held.reshape(-1, batch, count).transpose(0, 2, 1), times)
    return values, X


def tears_solved(native, ts, xs, zs, pp, method):
    """The tears at each (t, x) (as columns, pp one column or one each), solved from a fixed
    step's (its last stage's, at another state)."""
    if not len(zs):
        return zs
    solved_tears, solved = evaluate(native.tear_solver(len(ts)), ts[None, :], xs, zs, pp)
    if not np.all(solved):
        t_bad = float(np.min(ts[solved.ravel() == 0]))
        raise IntegratorFailed(f"the native `{method}` run leaves the loop blocks unsolved at "
                               f"t = {t_bad:g} s", None, t_bad)
    return solved_tears


def _start_tears(native, env, batch: int):
    """The blocks' start values as bind() made them, (tears, batch); None where a block's are
    not at hand or it is a constraint of index reduction (the Python backend watches those)."""
    if native.constraints or any(k is None for _, k in native.blocks):
        return None
    parts = []
    for size, k in native.blocks:
        start = np.asarray(env[k][-1], dtype=float)
        parts.append(np.broadcast_to(start.reshape(size, -1), (size, batch)))
    return np.vstack(parts)


def repair(native, t, X, Z, PP, python_tears):
    """The recorded values and the assertions (as columns) of samples whose tears IDAS did not
    leave solved: polished by two chord-Newton steps, and where that does not solve them,
    python_tears(i), the Python backend's solve."""
    solved, values, held = evaluate(native.repaired(len(t)), t[None, :], X, Z, PP)
    for i in np.flatnonzero(solved.ravel() == 0):
        args = (float(t[i]), X[:, i], python_tears(i), PP[:, i])
        values[:, i] = evaluate(native.output, *args)[0].ravel()
        if native.checks:
            held[:, i] = evaluate(native.check_values, *args)[0].ravel()
    return values, held


def _segments(native, s, times, corners, x, P, batch, progress, consistent_tears):
    """The adaptive methods natively: IDAS (or CVODES) from corner to corner over the output
    times, the tears consistent where a segment starts. (X, Z) at the output times. A run of
    up to CHAINED segments is one call (each member's segments in a thread of its own, one
    after the other); where the tears at a corner turn out not to be consistent after all (a
    source that jumps there), the segments from that corner on go one at a time, the tears
    solved again at each corner that needs it."""
    n, m = x.shape[0], len(native.tear_names)
    start, stop = float(times[0]), float(times[-1])
    edges = [start] + [c for c in corners if start < c < stop] + [stop]
    spans, insides = [], []
    for a, b in zip(edges, edges[1:]):
        insides.append(np.flatnonzero((times > a) & (times <= b)))
        grid = list(times[insides[-1]])
        spans.append((a, tuple(grid if grid and grid[-1] == b else grid + [b])))
    X = np.empty((len(times), n, batch))
    Z = np.empty((len(times), m, batch))
    tol = np.array([s.rtol, s.atol])

    def consistent(k, x, z):  # the tears at the start of span k
        return not m or np.all(evaluate(native.consistency_of(batch), edges[k], x, z, np.vstack(
            [P, np.full((1, batch), edges[k + 1])]), tol)[0] <= CONSISTENT)

    z = consistent_tears(start, x, None, edges[1])
    k, chained = 0, len(spans) <= CHAINED
    while k < len(spans):
        if k > 0 and not consistent(k, x, z):
            z = consistent_tears(edges[k], x, z, edges[k + 1])
        run = spans[k:] if chained else spans[k:k + 1]
        caps = [np.nextafter(edges[i + 1], edges[i]) for i in range(k, k + len(run))]
        PP = np.vstack([np.repeat(P, len(run), axis=1), np.tile(caps, batch)[None, :]])
        try:
            with quiet():
                xf, zf = evaluate(integrators.segments(native, tuple(run), s, batch), x, z, PP,
                                  outputs=2)
        except RuntimeError as exc:
            a, b = edges[k], edges[k + len(run)]
            raise IntegratorFailed(f"the native integrator ({native.engine}) failed between "
                                   f"t = {a:g} and {b:g} s: {sundials_reason(exc)}", None,
                                   a) from None
        xf = xf.reshape(n, batch, -1)
        xf[native.discrete] = x[native.discrete, :, None]  # held, not integrated
        zf = zf.reshape(m, batch, xf.shape[2])
        done = accepted = 0
        for i, (a, grid) in enumerate(run):
            if i and not consistent(k + i, xf[:, :, done - 1], zf[:, :, done - 1]):
                chained = False  # from this corner on, a segment at a time
                break
            at = np.searchsorted(times, a)
            if at < len(times) and times[at] == a:  # the value after a corner is the right one
                X[at], Z[at] = x, z
            inside = insides[k + i]
            X[inside] = xf[:, :, done:done + len(inside)].transpose(2, 0, 1)
            Z[inside] = zf[:, :, done:done + len(inside)].transpose(2, 0, 1)
            done += len(grid)
            x, z = xf[:, :, done - 1], zf[:, :, done - 1]
            if progress is not None:  # a segment at a time: its samples all arrive at once
                for t in grid:
                    progress(t)
            accepted += 1
        k += accepted
    return X, Z


def _fixed_steps(native, s, times, corners, x, z, P, batch, progress):
    """`euler` or `rk4` natively: the steps of the Python backend (its grid of `step`, the
    output times and the corners), up to STEPS of them in one call. (X, Z) at the output
    times."""
    n, m = x.shape[0], z.shape[0]
    points = fixed_points(times, corners, s.step)
    a, b = points[:-1], points[1:]
    caps = np.nextafter(b, a)  # the left limit of each step's end, where a source has a corner
    after = np.searchsorted(points, times) - 1  # the step each output time ends
    X = np.empty((len(times), n, batch))
    Z = np.empty((len(times), m, batch))
    X[0], Z[0] = x, z
    for first in range(0, len(a), STEPS):
        count = min(STEPS, len(a) - first)
        chunk = slice(first, first + count)
        row = lambda v: np.tile(v[chunk], batch)[None, :]  # noqa: E731
        xs, zs, off = evaluate(integrators.steps(native, s.method, batch, count), row(a),
                               row(b - a), row(caps), x, z, P)
        xs, zs = xs.reshape(n, batch, count), zs.reshape(m, batch, count)
        bad = np.flatnonzero((off.reshape(batch, count) > 0).any(axis=0))
        if bad.size:
            t = float(a[first + bad[0]])
            raise IntegratorFailed(f"the native `{s.method}` step from t = {t:g} s left the "
                                   "loop blocks unsolved", None, t)
        for i in np.flatnonzero((after >= first) & (after < first + count)):
            X[i], Z[i] = xs[:, :, after[i] - first], zs[:, :, after[i] - first]
            if progress is not None:  # a call at a time: its samples all arrive at once
                progress(float(times[i]))
        x, z = xs[:, :, -1], zs[:, :, -1]
    return X, Z


def check_assertions(native, held, times):
    """The assertions' values (checks, samples, members): the earliest that failed stops the
    run with its message, place and time (the Python backend, run then, finds its exact
    time)."""
    ok = held.astype(bool)
    if ok.all():
        return
    checks, samples, members = np.nonzero(~ok)
    first = int(np.argmin(samples))
    _, message, place = native.checks[int(checks[first])]
    raise ModelError(f"assertion failed: {message}" if message else "assertion failed", place,
                     float(times[int(samples[first])]),
                     int(members[first]) if ok.shape[2] > 1 else None)


def sundials_reason(exc: RuntimeError) -> str:
    text = str(exc)
    for line in text.splitlines():
        if "returned" in line:
            return line.strip().split(": ", 1)[-1]
    return text.strip().splitlines()[-1] if text.strip() else "no reason given"


class quiet:
    """Standard error closed while SUNDIALS tries: it prints what it gave up on, and a
    failure that the retry mends is no news (one that it does not is reported, once)."""

    null = None  # the file descriptor of os.devnull, opened once

    def __enter__(self):
        sys.stderr.flush()
        if quiet.null is None:
            quiet.null = os.open(os.devnull, os.O_WRONLY)
        self.saved = os.dup(2)
        os.dup2(quiet.null, 2)

    def __exit__(self, *exc):
        os.dup2(self.saved, 2)
        os.close(self.saved)
