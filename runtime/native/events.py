"""The native backend's event loop: a member with `when`s and watched relations integrated by
SUNDIALS (or by the compiled fixed steps) from one event to the next, the crossings located on
the integration's own output, and the `when`s fired by the Python backend's event loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import support
from ..engine.events import EventLoop, crossed, last_side
from ..engine.integrate import FIXED
from ..engine.results import TERMINATE
from ..limits import MODE_ROUNDS
from . import integrators
from .functions import STEPS, Native, evaluate
from .integrators import MAX_STEPS
from .run import IntegratorFailed, check_assertions, quiet, repair, sundials_reason, tears_solved
from .trace import bound_env

LOCATE_POINTS = 32  # the grid of a round of locating an event
MAX_STALLS = 20  # events in a row without the time moving on
RETRY_STEPS = 2_000  # the steps to a sample of a stretch toward where one failed


def simulate_events(native: Native, model, p: dict, s, times, corners, x0, progress=None):
    """One member with its events, on the native backend: IDAS (or CVODES) integrates from one
    event to the next with the watched relations fixed (parameters of the graph), the crossing
    functions are compared at every output time, a crossing is located by rounds of a
    time-scaled integration over a grid, and the `when`s fire as on the Python backend (its
    event loop, with the Python model). (the recorded values (values, samples), the states
    (samples, n), the event log, the states on both sides of each event, where the run ended)."""
    python = model.bind(p)
    loop = EventLoop(model, lambda t, x, want: python(t, list(x), want), p, s)
    loop.located = None  # the native loop's own: the event it located last (_Located)
    loop.failed = None  # and where a stretch failed last, since the last event
    env = bound_env(python)
    E = native.parameter_rows(env, 1)[:, 0].tolist()
    identifiers = {name: ident for ident, name in model.NAMES.items()}
    tears = [identifiers[name] for name in native.tear_names]
    n, m = len(native.states), len(tears)
    start, stop = float(times[0]), float(times[-1])
    edges, sampled_at = loop.schedule(corners, start, stop)

    def tears_at(t, x):
        if not m:
            return np.zeros(0)
        values = python(t, list(x), "all")
        return np.array([float(np.ravel(values[i])[0]) for i in tears])

    def held(x):
        """What is held between events, as the event loop left it: the watched relations,
        the discretes."""
        return [float(bool(support.FROZEN.get(k, False))) for k in native.mode_keys] + \
            [float(x[i]) for i in native.discrete]

    def params(modes, cap):
        return np.array(E + modes + [cap])

    X = np.full((len(times), n), np.nan)
    Z = np.full((len(times), m), np.nan)
    PP = np.zeros((len(times), len(E) + len(native.mode_keys) + len(native.discrete) + 1))

    def keep(t, x, z, pp):
        k = np.searchsorted(times, t)
        if k < len(times) and times[k] == t:
            X[k], Z[k], PP[k] = x, z, pp
            if progress is not None:
                progress(t)

    advance = _fixed_until_event if s.method in FIXED else _until_event
    t = since = start
    x = loop.start(start, np.array(x0, dtype=float).ravel(), edges[0],
                   sampled_at.get(start, ()))
    modes = held(x)
    z = tears_at(t, x)
    keep(t, x, z, params(modes, stop))
    ends: list[float] = []
    try:
        for k, edge in enumerate(edges):
            while t < edge and loop.terminated is None:
                t, x, z, modes = advance(native, loop, t, x, z, modes, edge, times, params,
                                         keep, tears_at, held, s, crossed, last_side)
                ends.append(t)
                if len(ends) > MAX_STALLS and ends[-1] - ends[-1 - MAX_STALLS] < \
                        1e-6 * (stop - start) and t < edge:
                    # stretches that end at once at crossings of their own making: the Python
                    # backend's event loop takes over
                    raise IntegratorFailed(f"the native event loop does not get past t = {t:g} "
                                           "s", None, t)
            if loop.terminated is not None:
                break
            if edge < stop or edge in sampled_at:
                following = edges[min(k + 1, len(edges) - 1)]
                count = len(loop.log)
                x = loop.time_event(edge, x, since, following, sampled_at.get(edge, ()))
                modes = held(x)
                z = tears_at(edge, x)
                if len(loop.log) > count or edge < stop:
                    keep(edge, x, z, params(modes, following))
            else:  # the stop is no event, but what is recorded there is right-continuous too
                support.capture_modes(lambda: python(stop, list(x), "derivatives"))
                modes = held(x)
                z = tears_at(stop, x)
                keep(stop, x, z, params(modes, stop))
            since = edge
    finally:
        support.release_modes()
    end = t
    if loop.terminated is not None:
        keep_rows = times <= end
        times = np.append(times[keep_rows & (times < end)], end)
        X = np.vstack([X[keep_rows & (np.arange(len(X)) < len(times) - 1)], x[None, :]])
        Z = np.vstack([Z[:len(times) - 1], z[None, :]])
        PP = np.vstack([PP[:len(times) - 1], params(modes, end)[None, :]])
    tol = [s.rtol, s.atol]
    close, values, held = evaluate(native.samples_of(len(times)), times[None, :], X.T, Z.T,
                                   PP.T, tol)
    bad = np.flatnonzero(close.ravel() == 0)
    if bad.size:
        values[:, bad], held[:, bad] = repair(
            native, times[bad], X[bad].T, Z[bad].T, PP[bad].T,
            lambda i: tears_at(float(times[bad[i]]), X[bad[i]]))
    if native.checks:
        check_assertions(native, held[:, :, None], times)
    log = list(loop.log) + ([(end, TERMINATE + loop.terminated, None)]
                            if loop.terminated is not None else [])
    return values, X, log, loop.pairs, times


def _until_event(native, loop, t, x, z, modes, edge, times, params, keep, tears_at, held, s,
                 crossed, last_side):
    """From t toward `edge`: to the edge, or to the first crossing, located and fired.
    (t, x, z, modes) where it stopped."""
    pp = params(modes, np.nextafter(edge, t))
    grid = _stretch(t, edge, times, _last_gap(loop.log))
    if loop.failed is not None and loop.failed <= t:
        loop.failed = None
    while loop.failed is not None and grid[-1] >= loop.failed:
        if grid[-1] - t <= loop.tolerance:  # halving gets no closer: the failure is here
            raise IntegratorFailed(f"the native integrator does not get past t = "
                                   f"{loop.failed:g} s", None, t)
        grid = _shorter(t, grid)
    while True:
        width, count = grid[-1] - t, len(grid)
        # toward where the integrator failed, a failure costs fewer steps
        steps = MAX_STEPS if loop.failed is None else RETRY_STEPS
        try:
            xs, zs = _integrate(native, lambda retry: integrators.scaled(
                native, count, s, width * _xdot(native, t, x, z, pp), steps) if retry
                else integrators.scaled(native, count, s, None, steps),
                t, x, z, np.concatenate([pp, [t, width]]),
                f"between t = {t:g} and {grid[-1]:g} s")
            break
        except IntegratorFailed:
            # the dynamics past a crossing may be what the integrator cannot get through
            # (what its event changes: a current that is stopped there chatters at 0 if it
            # is not), so shorter stretches try to reach the crossing before the failure counts
            if width <= loop.tolerance:
                raise
            loop.failed = grid[-1]
            grid = _shorter(t, grid)
    g_before, c_before = (v.ravel() for v in evaluate(native.events, loop.after(t, edge), x,
                                                      z, pp))
    located = _located_here(loop, t, x)
    if located is not None:
        # right after a branch's event, the states as they were: each crossing on the side
        # where it was located (the tears solved anew there move one at 0 by round-off only,
        # and a crossing back and forth by round-off would stall the run)
        g_before = np.where(np.sign(g_before) != np.sign(located.crossings),
                            located.crossings, g_before)
    # the tears at the samples solved anew: IDAS interpolates them with its states, and where
    # the states rest (its steps long) a tear that moves is off there, its crossing late
    zs = _tears_at(native, np.array(grid), xs, zs, pp)
    g_all = evaluate(native.events_over(len(grid)), np.array(grid)[None, :], xs, zs, pp)[0]
    # a crossing function exactly 0 where the stretch starts crosses where it leaves 0 (a
    # state held at 0 until a time event, then moving: the strict relation on it changes, as
    # on the Python backend); where it only drifts within atol of 0 (a speed `reinit` to 0
    # on a stop, moved by the round-off of the tears), it is on the side it drifts to (else
    # the round-off would fire the event again), and so at the run's start itself, where the
    # start's branches were taken at the right limit, as the Python backend takes them
    on_side = (np.abs(g_all[:, 0]) <= s.atol) | (t <= s.start)
    g = np.where((g_before == 0) & on_side, g_all[:, 0], g_before)
    for j, tj in enumerate(grid):
        changed = [i for i in loop.watched if crossed(g[i], g_all[i, j])]
        if changed:
            a = grid[j - 1] if j else t
            xa = xs[:, j - 1] if j else x
            za = zs[:, j - 1] if j else z
            t_event, x_event, z_event, first = _locate(native, a, tj, xa, za, pp, g, changed,
                                                       loop.tolerance, crossed, s)
            seen = _agreed(loop, t_event, x_event, g[first], first, crossed)
            loop.located = _Located.at(native, t_event, x_event, z_event, pp)
            # the conditions before the event: as at the start, since no watched relation
            # changed in between
            return _fire(loop, t_event, x_event, first, c_before, edge, params, keep,
                         tears_at, held, seen)
        keep(tj, xs[:, j], zs[:, j], pp)
        g = last_side(g, g_all[:, j])
    return grid[-1], xs[:, -1], zs[:, -1], modes


def _tears_at(native, ts, xs, zs, pp):
    """The tears at the samples (t, x), solved anew where Newton converges with the branches
    held (past a crossing it may not: there IDAS's own stay)."""
    if not len(zs):
        return zs
    solved_tears, solved = evaluate(native.tear_solver(len(ts)), ts[None, :], xs, zs, pp)
    return np.where(solved.ravel()[None, :] != 0, solved_tears, zs)


def _agreed(loop, t, x, side, i, crossed) -> float:
    """Where the Python model, which fires the event, sees crossing `i` (from `side`): the
    located time t, or moved on within the location's tolerance; the two may evaluate a
    source at the bracket's end with different round-off (a sawtooth at the end of its
    period), and an event the Python model does not see there changes nothing, the crossing
    then lost for good."""
    for k in range(5):
        at = t + k * loop.tolerance / 4
        if crossed(side, loop.crossings(at, x)[i]):
            return at
    return t


def _shorter(t, grid) -> list:
    """The first half of a stretch from t."""
    return grid[:len(grid) // 2] if len(grid) > 1 else [t + (grid[0] - t) / 2]


def _fire(loop, t, x, first, before, edge, params, keep, tears_at, held, seen=None):
    """The event at t, of the `first` crossing: a branch's switch logged (once while the
    branches settle), the `when`s fired by the Python backend's event loop (`before`: their
    conditions before it) at `seen` (t, or where the Python model sees the crossing: see
    _agreed), the branches and the tears taken anew there. (t, x, z, modes) after it."""
    text, _ = loop.model.CROSSINGS[first]
    again = loop.log and loop.log[-1][1] == text and \
        abs(loop.log[-1][0] - t) <= 10 * loop.tolerance  # branches settling
    if not again:
        loop.branch_switched(t, x, first)
    x_new = loop.fire_logged(t if seen is None else seen, x, [bool(c) for c in before])
    loop.failed = None  # the dynamics may have changed
    located = _located_here(loop, t, x_new)
    # the branches as the located point has them, where the firing left the states there
    modes = located.modes if located is not None else held(x_new)
    z_new = tears_at(t, x_new)
    keep(t, x_new, z_new, params(modes, edge))
    return t, x_new, z_new, modes


@dataclass(frozen=True)
class _Located:
    """Where the native loop located an event: the branches there (what is held between
    events: the branches, then the discretes) and the crossings with them, settled from the
    tears that located it: each relation computed anew, the tears solved again for the
    branches so found, until they stay (a switch that switches others, a transistor that
    turns off and the diode that takes over its current, as the Python backend's capture of
    the branches settles them)."""
    t: float
    x: np.ndarray
    crossings: np.ndarray
    modes: list

    @classmethod
    def at(cls, native, t, x, z, pp):
        first = len(pp) - 1 - len(native.discrete) - len(native.mode_keys)
        rows = slice(first, first + len(native.mode_keys))
        for _ in range(MODE_ROUNDS):  # settling the branches where an event was located
            branches = [float(bool(v)) for v in evaluate(native.relations, t, x, z, pp)[0].ravel()]
            if branches == list(pp[rows]):
                break
            pp = pp.copy()
            pp[rows] = branches
            if len(z):
                solved_tears, solved = evaluate(native.tear_solver(1), t, x, z, pp)
                if not np.all(solved):
                    break
                z = solved_tears.ravel()
        crossings = evaluate(native.events, t, x, z, pp)[0].ravel()
        return cls(t, np.array(x), crossings, list(pp[rows])
                   + [float(x[i]) for i in native.discrete])


def _located_here(loop, t, x) -> _Located | None:
    """The event last located, where the run is at it still (at its time, in its states)."""
    located = loop.located
    return located if located is not None and located.t == t and \
        np.array_equal(located.x, x) else None


def _fixed_until_event(native, loop, t, x, z, modes, edge, times, params, keep, tears_at,
                       held, s, crossed, last_side):
    """`euler` or `rk4` from t toward `edge`, the Python backend's steps (`step` apart from t,
    the last one to the edge), up to STEPS of them: to where they end, or to the first crossing,
    located and fired. The crossing functions are compared, and the output times recorded, at
    each step's end and at the output times inside a step (a partial step from its start, as
    the Python backend takes them), with the tears solved there; a crossing is located by
    rounds of LOCATE_POINTS partial steps until the bracket is within `eventtol`. (t, x, z,
    modes) where it stopped."""
    h = s.step
    ends, at = [], t
    while at < edge and len(ends) < STEPS:
        at = edge if edge - at <= h else at + h
        ends.append(at)
    ends = np.array(ends)
    starts = np.concatenate([[t], ends[:-1]])
    pp = params(modes, np.nextafter(edge, t))  # the crossings and the tears at their times
    P = params(modes, 0.0)[:-1]
    count = len(ends)
    dts = ends - starts
    xs, zs, off = evaluate(integrators.steps(native, s.method, 1, count), starts[None, :],
                           dts[None, :], np.nextafter(starts + dts, starts)[None, :], x, z, P)
    if np.any(off > 0):
        t_bad = float(starts[int(np.argmax(off.ravel() > 0))])
        raise IntegratorFailed(f"the native `{s.method}` step from t = {t_bad:g} s left the loop "
                               "blocks unsolved", None, t_bad)
    # where the steps start (their states and tears) and the points compared: the step ends
    # and the output times inside a step, in time order
    x_start = np.hstack([x[:, None], xs[:, :-1]])
    z_start = np.hstack([z[:, None], zs[:, :-1]])
    inside = times[(times > t) & (times < ends[-1]) & ~np.isin(times, ends)]
    owner = np.searchsorted(ends, inside)  # the step each lies in
    ts = np.concatenate([ends, inside])
    order = np.argsort(ts, kind="stable")
    partial = _partial_steps(native, s.method, starts[owner], inside, x_start[:, owner],
                             z_start[:, owner], P)
    points_x = np.hstack([xs, partial[0]])[:, order]
    points_z = np.hstack([zs, partial[1]])[:, order]
    ts, steps_of = ts[order], np.concatenate([np.arange(count), owner])[order]
    points_z = tears_solved(native, ts, points_x, points_z, pp, s.method)
    g_all = evaluate(native.events_over(len(ts)), ts[None, :], points_x, points_z, pp)[0]
    z_t = tears_solved(native, np.array([t]), x[:, None], z[:, None], pp, s.method)[:, 0]
    g, before = (np.ravel(v) for v in evaluate(native.events, loop.after(t, edge), x, z_t, pp))
    previous = t
    for j, tj in enumerate(ts):
        changed = [i for i in loop.watched if crossed(g[i], g_all[i, j])]
        if changed:
            k = steps_of[j]
            t_event, x_event, _, first = _locate_fixed(
                native, loop, s.method, starts[k], x_start[:, k], z_start[:, k], P, pp,
                previous, tj, g, changed, crossed)
            return _fire(loop, t_event, x_event, first, before, edge, params, keep, tears_at,
                         held, _agreed(loop, t_event, x_event, g[first], first, crossed))
        keep(tj, points_x[:, j], points_z[:, j], pp)
        g, previous = last_side(g, g_all[:, j]), tj
    return float(ends[-1]), xs[:, -1], zs[:, -1], modes


def _partial_steps(native, method, starts, ends, x, z, P):
    """The states and tears at `ends`, each by one step from its start (x, z there)."""
    if not len(ends):
        return np.zeros((len(x), 0)), np.zeros((len(z), 0))
    dts = ends - starts
    pp = np.vstack([np.repeat(P[:, None], len(ends), axis=1),
                    np.nextafter(starts + dts, starts)[None, :]])
    xs, zs, _ = evaluate(integrators.partial_steps(native, method, len(ends)), starts[None, :],
                         dts[None, :], x, z, pp)
    return xs, zs


def _locate_fixed(native, loop, method, start, x0, z0, P, pp, a, b, g_a, changed, crossed):
    """The earliest crossing of `changed` in (a, b], both inside the step from `start` (x0, z0
    there), on partial steps from there. (its time, the states and tears there, which
    crossing)."""
    def points(a, ts, at):
        xs, zs = _partial_steps(native, method, np.full(len(ts), start), ts,
                                np.repeat(x0[:, None], len(ts), axis=1),
                                np.repeat(z0[:, None], len(ts), axis=1), P)
        zs = tears_solved(native, ts, xs, zs, pp, method)
        return xs, zs, evaluate(native.events_over(len(ts)), ts[None, :], xs, zs, pp)[0]

    return _bracketed(a, b, (x0, z0), points, g_a, changed, loop.tolerance, crossed)


def _bracketed(a, b, at, points, g_a, changed, tolerance, crossed):
    """The earliest crossing of `changed` in (a, b] (at: the states and tears at a): rounds over
    LOCATE_POINTS points of the bracket, `points(a, ts, at)` giving the states, tears and
    crossing functions there, each round narrowing the bracket to the first point where one
    crosses, until it is no longer than `tolerance`. (its time, the states and tears there,
    which crossing)."""
    crossed_at_b = None  # the states and tears at b where a round saw the crossing there
    while True:
        ts = a + (b - a) * np.arange(1, LOCATE_POINTS + 1) / LOCATE_POINTS
        ts[-1] = b
        xs, zs, g_all = points(a, ts, at)
        hit = next(((j, now[0]) for j in range(LOCATE_POINTS)
                    if (now := [i for i in changed if crossed(g_a[i], g_all[i, j])])), None)
        if hit is None:
            # no crossing before b on the finer points: the event is at b. Where this round,
            # integrated over a shorter way, put a crossing function exactly back onto 0 (a
            # state `reinit` onto the threshold moves less than an ulp there), the states are
            # those of the round that saw it cross at b
            onto = crossed_at_b is not None and any(g_all[i, -1] == 0 for i in changed)
            x_b, z_b = crossed_at_b if onto else (xs[:, -1], zs[:, -1])
            return b, x_b, z_b, changed[0]
        j, first = hit
        lo = ts[j - 1] if j else a
        if ts[j] - lo <= tolerance or b - a <= tolerance:
            return float(ts[j]), xs[:, j], zs[:, j], first
        if j:
            at = (xs[:, j - 1], zs[:, j - 1])
        a, b = lo, float(ts[j])
        crossed_at_b = (xs[:, j], zs[:, j])


STRETCH = 1024  # samples a stretch of the native event loop integrates at most
MIN_STRETCH = 8  # and at least, where events come close after one another


def _last_gap(log) -> float | None:
    """The time between the last two events of the log, None before the second."""
    last = None
    for t, _, _ in reversed(log):
        if last is None:
            last = t
        elif t != last:
            return last - t
    return None


def _stretch(t, edge, times, gap: float | None = None) -> list:
    """The times a stretch from t integrates to: up to the next sample where t is none (after
    an event), else a power of two (up to STRETCH) of equally spaced samples, else to the edge;
    equal steps, so that an integrator of the time scaled to them serves every stretch of that
    length. (Long stretches: each start of IDAS costs accuracy as well as time.) Where events
    came `gap` apart, a stretch reaches about twice as far, not further: the integration past
    the next event is thrown away (the Python backend's steps stop there by themselves)."""
    after = times[np.searchsorted(times, t, "right"):np.searchsorted(times, edge, "right")]
    if not len(after):
        return [edge]
    step = after[0] - t
    if len(after) > 1 and abs((after[1] - after[0]) - step) > 1e-9 * step:
        return [float(after[0])]  # t is between two samples
    equal = np.abs(np.diff(after[:STRETCH]) - step) <= 1e-9 * step
    n = 1 + (len(equal) if equal.all() else int(np.argmin(equal)))
    if gap is not None and gap > 0:
        n = min(n, max(MIN_STRETCH, int(2 * gap / step) + 1))
    n = 1 << (n.bit_length() - 1)  # a power of two: a few integrators serve every stretch
    return after[:n].tolist()


def _integrate(native, make, t, x, z, pp, what: str):
    """One member by the integrator `make(False)`: its states and tears on its grid. Where
    IDAS's own consistent initialization fails on tears that are consistent already (its line
    search finds no step to take), again by `make(True)`: the derivatives at the start given,
    no initialization."""
    with quiet():
        for retry in (False, True) if native.tear_names else (False,):
            try:
                xs, zs = evaluate(make(retry), x, z, pp, outputs=2)
                xs[native.discrete] = np.asarray(x)[native.discrete, None]  # held
                return xs, zs
            except RuntimeError as exc:
                first = exc
    raise IntegratorFailed(f"the native integrator ({native.engine}) failed {what}: "
                           f"{sundials_reason(first)}", None, t) from None


def _xdot(native, t, x, z, pp):
    """The derivatives of the states at (t, x, z)."""
    return evaluate(native.dae_function, t, x, z, pp, (), outputs=1)[0].ravel()


def _locate(native, a, b, xa, za, pp, g_a, changed, tolerance, crossed, s):
    """The earliest crossing of `changed` in (a, b], on rounds of the time-scaled integration
    from the last point before it. (its time, the states and tears there, which crossing)."""
    locate = integrators.scaled(native, LOCATE_POINTS, s)

    def points(a, ts, at):
        width = ts[-1] - a
        xs, zs = _integrate(native, lambda retry: integrators.scaled(
            native, LOCATE_POINTS, s, width * _xdot(native, a, *at, pp)) if retry else locate,
            a, *at, np.concatenate([pp, [a, width]]),
            f"locating an event between t = {a:g} and {ts[-1]:g} s")
        zs = _tears_at(native, ts, xs, zs, pp)  # as in _until_event
        return xs, zs, evaluate(native.events_over(LOCATE_POINTS), ts[None, :], xs, zs, pp)[0]

    return _bracketed(a, b, (xa, za), points, g_a, changed, tolerance, crossed)
