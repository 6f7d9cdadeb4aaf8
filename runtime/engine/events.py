"""The event loop: state events located, `when` bodies applied, time events hit.

A run with `when`s integrates one member at a time. After each step the zero-crossing
functions (lhs - rhs of each relation of a `when` condition) are compared with their values
before it; where one changed sign, the earliest crossing is located by bisection, within
`eventtol`, on the integrator's dense output (adaptive methods) or on steps taken again from the
step's start (fixed-step methods). At the event, the `when`s whose condition turned from false
to true fire: their bodies read the values from before the event and take effect together; then
the conditions are evaluated again and those that turned true fire in the same instant (event
iteration, at most 100 rounds). The integration restarts from the event.

Time events are the instants of `sample(t0, dt)`, the corners of the sources and the times where
a relation of `time` and parameters only changes (those are never watched as state events):
the integration stops on them exactly, and they are right-continuous, as the sources are
(`time > t0` holds from t0 on, as `time >= t0` does): what holds from such an instant on is
evaluated just after it, what held before just before it.

An event is an instant: the branches that switch there and the `when`s that fire there (the
event iteration's rounds included) are one event, as Modelica tools count them. The log keeps a
row for each of them, all at the instant's time; `maxevents` and chattering count instants.
Both backends run their events through this loop (runtime/native/events.py on the native one).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from .. import support
from ..errors import EventError, ModelError
from ..limits import EVENT_ROUNDS, beyond, how_many, limit
from . import integrate as integrators

MAX_EVENTS = 100_000  # in a run, unless `maxevents` says otherwise
# chattering: this many events in a row within CHATTER_SPAN of the run's span (the events of a
# condition that is switched back by what it switches, each a round-off apart)
CHATTER_EVENTS = 100
CHATTER_SPAN = 1e-9
# the crossings that are events of their own (those of a `when` are the `when`'s, those of a
# discrete equation its variable's change): a branch of an `if` switches
SWITCHES = ("a branch",)
# what switches, in a message about chattering: a branch, a discrete equation's variable
SWITCHED = ("a branch", "a discrete equation")


class EventLoop:
    def __init__(self, model, evaluate, p, settings):
        self.model = model
        self.evaluate = evaluate  # (t, list of floats, want)
        self.whens = model.WHENS
        self.branches = model.BRANCHES
        self.equations = model.DISCRETE_EQUATIONS
        span = settings.stop - settings.start
        self.tolerance = settings.eventtol if settings.eventtol is not None else \
            1e-12 * span + 1e-14
        self.max_events = int(settings.maxevents) if settings.maxevents is not None \
            else MAX_EVENTS
        self.chatter_span = CHATTER_SPAN * span
        self.log: list[tuple[float, str, tuple]] = []  # a row for each thing that happened
        self.instants: list[float] = []  # the events: the times of the log, each once
        timed = set(model.TIMED)  # time events, not watched
        self.watched = [i for i in range(len(model.CROSSINGS)) if i not in timed]
        self.fired: dict[tuple, int] = {}  # (what, where) -> how often it happened
        self.samples = []
        for k, (t0, dt) in enumerate(model.samples(p)):
            self.samples.append((float(t0), float(dt)))
        self.terminated: str | None = None
        self.jacobian = None  # d der(x)/dx as a dense matrix of (t, x), for the implicit methods
        self.pairs: list[tuple[float, np.ndarray, np.ndarray]] = []  # (t, before, after)

    def happened(self, t, text, place):
        """What happened at t logged, and counted against `maxevents` where it is a new
        instant: more than `maxevents` events, or CHATTER_EVENTS in a row within a billionth
        of the run, are chattering, an error that names the condition that happens most."""
        self.log.append((t, text, place))
        key = (text, place)
        self.fired[key] = self.fired.get(key, 0) + 1
        if self.instants and self.instants[-1] == t:
            return
        self.instants.append(t)
        many = len(self.instants) > self.max_events
        if many or (len(self.instants) >= CHATTER_EVENTS and
                    t - self.instants[-CHATTER_EVENTS] <= self.chatter_span):
            worst = max(self.fired, key=self.fired.get)
            what = (f"`{worst[0].split(': ', 1)[-1]}` switched" if worst[0].startswith(SWITCHED)
                    else f"`{worst[0]}` fired")
            why = (f"more than {self.max_events} events (`maxevents` in the `simulate` block "
                   "raises the limit)" if many else
                   f"{CHATTER_EVENTS} events within {t - self.instants[-CHATTER_EVENTS]:.3g} s")
            raise EventError(f"the model chatters: {why}; {what} {self.fired[worst]} times",
                             worst[1], t)

    def branch_switched(self, t, x, first):
        """The event of crossing `first` where it is a branch of an `if`: logged, counted."""
        text, place = self.model.CROSSINGS[first]
        if text.startswith(SWITCHES):
            self.happened(t, text, place)
            self._paired(t, x, x)

    def fire_logged(self, t, x, before, sampled=(), at=None, initial=False):
        """fire(), keeping the states on both sides of the instant when something fired."""
        count = len(self.log)
        after = self.fire(t, x, before, sampled, at, initial)
        if len(self.log) > count:
            self._paired(t, x, after)
        return after

    def _paired(self, t, before, after):
        """The states on both sides of the event at t: one pair an instant."""
        if self.pairs and self.pairs[-1][0] == t:
            before = self.pairs.pop()[1]
        self.pairs.append((t, np.array(before, dtype=float), np.array(after, dtype=float)))

    # ---- time events ----------------------------------------------------------------------

    def schedule(self, corners, start, stop):
        """The time events of a run from start to stop: (their times, the last one `stop`; the
        `when`s of the sample instants at each time). Times closer together than round-off
        are one instant (two samples at 0.01 and 0.010000000000000002, a sample on a corner),
        at the first of them, or at the start or the stop where one is that near: the
        clusters of integrate.corner_clusters."""
        samples = self.sample_instants(start, stop)
        clusters = integrators.corner_clusters(list(corners) + [at for at, _ in samples],
                                               start, stop)
        firsts = [lo for lo, _ in clusters]
        sampled_at: dict[float, list[int]] = {}
        for at, k in samples:
            j = bisect.bisect_right(firsts, at) - 1
            instant = firsts[j] if j >= 0 and at <= clusters[j][1] else \
                start if at - start < stop - at else stop
            sampled_at.setdefault(instant, []).append(k)
        return firsts + [stop], sampled_at

    def before(self, t, since):
        """A time just before the event at t (the event before it at `since`), where what held
        until t is evaluated: within eventtol of t (and clear of round-off)."""
        return max(t - self._near(t), (since + t) / 2)

    def after(self, t, until):
        """A time just after the event at t (the next time event at `until`), where what holds
        from t on is evaluated."""
        return min(t + self._near(t), (t + until) / 2)

    def _near(self, t):
        return max(self.tolerance / 2, 64 * np.spacing(abs(t)))

    def start(self, t, x, until, sampled=()):
        """The run's start at t (the first time event after it at `until`): the branches as they
        hold from t on, and the start instant's event iteration: the discrete equations
        evaluated, `when initial()` and the `sample`s of t fired (no other `when` fires at the
        start). The state after it."""
        right = self.after(t, until)
        return self.fire_logged(t, x, [False] * len(self.whens), sampled, right, initial=True)

    def time_event(self, t, x, since, until, sampled=()):
        """The time event at t (the event before it at `since`, the next time event at
        `until`; `sampled`: the `when`s of its sample instants): the branches of the `if`s
        whose crossing functions change sign from just before t to just after it logged (with
        the branches held, as a state event logs the crossing it located: those that switch
        because these did switch with them, unlogged), then the `when`s fired whose conditions
        turn true from just before t to just after it. The state after it."""
        left, right = self.before(t, since), self.after(t, until)
        g_left, c_left = self.state(left, x)
        g_right = self.crossings(right, x)
        for i in range(len(g_left)):
            if crossed(g_left[i], g_right[i]):
                self.branch_switched(t, x, i)
        return self.fire_logged(t, x, c_left, sampled, right)

    # ---- what the model says -------------------------------------------------------------

    def crossings(self, t, x):
        return self.state(t, x)[0]

    def state(self, t, x):
        """(the crossing functions, the `when` conditions) at (t, x), in one evaluation."""
        g, c = self.evaluate(t, list(x), "events")
        return np.array([float(v) for v in g]), [bool(v) for v in c]

    def conditions(self, t, x):
        _, c = self.evaluate(t, list(x), "events")
        return [bool(v) for v in c]

    def sample_instants(self, start, stop):
        """(time, when index) of every sample instant from start to stop."""
        out = []
        for k, (text, place, sample, actions) in enumerate(self.whens):
            if sample is None:
                continue
            t0, dt = self.samples[sample]
            if not dt > 0:
                raise ModelError(f"`sample(t0, dt)` needs dt > 0, not {dt:g}", place)
            first = max(0, math.ceil((start - t0) / dt - 1e-9))
            count = (stop - max(start, t0)) / dt
            if count > limit("SAMPLES"):
                raise ModelError(f"`sample({t0:g}, {dt:g})` has {how_many(count)} instants from "
                                 f"{start:g} to {stop:g} s; {beyond('SAMPLES')}", place)
            k_ = first
            while t0 + k_ * dt <= stop + 1e-12 * abs(stop):
                out.append((t0 + k_ * dt, k))
                k_ += 1
        return sorted(out)

    # ---- firing ---------------------------------------------------------------------------

    def fire(self, t, x, before, sampled=(), at=None, initial=False):
        """The event iteration at t: the `when`s that turn true there (and those of the sample
        instants `sampled`) and the discrete equations, round by round as the language's
        rule says (docs/language.md, *The event iteration*): (1) the discrete equations, in
        their order, with the `pre` values from before the round; (2) the `when` conditions
        on the values after (1), a `when` firing where its condition is true now and was false
        before the round (the first round: `before`, just before the instant), only the first
        branch that fires of each statement; (3) its body, on the values after (1); all
        assignments at the end of the round; (4) another round while anything changed. At the
        start (`initial`), only `when initial()` and the samples fire. The new state. The
        rounds are evaluated at `at` (just after a time event), where the branches of the
        `if`s are taken from this instant on."""
        at = t if at is None else at
        x = np.array(x, dtype=float)
        # the branches of the `if`s as they are from this instant on: a `when` that reads one
        # sees its new side (`before` was evaluated on the old)
        support.capture_modes(lambda: self.evaluate(at, list(x), "derivatives"))
        was, sampled, changing, fired = list(before), list(sampled), [], []
        for rounds in range(1, EVENT_ROUNDS + 2):
            if rounds > EVENT_ROUNDS:
                self._unsettled(t, changing, fired)
            values, now, actions = self.evaluate(at, list(x), "initial" if initial else "round")
            new = x.copy()
            for (index, text, place), value in zip(self.equations, values):
                new[index] = float(value)
                if new[index] != x[index] and not initial:  # at the start: its start value
                    self.happened(t, f"a discrete equation changes: {text}", place)
            firing = [k for k, (b, c) in enumerate(zip(was, now))
                      if c and not b and (not initial or self.branches[k][2])] + sampled
            fired = self._first_branches(firing)
            assigned: dict[int, int] = {}
            for k in fired:
                text, place, _, acts = self.whens[k]
                self.happened(t, text, place)
                for (kind, target, action_place), value in zip(acts, actions[k]):
                    if kind == "terminate":
                        self.terminated = target
                        continue
                    if target in assigned and assigned[target] != k:
                        other = self.whens[assigned[target]]
                        raise EventError(
                            f"`{self.model.STATES[target]}` is assigned by two `when`s at the "
                            f"same instant: `{other[0]}` ({other[1][0]}:{other[1][1]}) and "
                            f"`{text}`", action_place, t)
                    assigned[target] = k
                    new[target] = float(value)
            changing = [i for i in range(len(x)) if new[i] != x[i]]
            x, was, sampled = new, now, []
            if self.terminated is not None or not changing:
                return x
            support.capture_modes(lambda: self.evaluate(at, list(x), "derivatives"))
        return x

    def _first_branches(self, firing) -> list[int]:
        """Of the `when` rows that fire, the first branch of each statement (one row of it:
        the conditions of a list share their body)."""
        first: dict[int, int] = {}
        for k in sorted(set(firing)):
            statement, branch, _ = self.branches[k]
            if statement not in first or branch < self.branches[first[statement]][1]:
                first[statement] = k
        return sorted(first.values())

    def _unsettled(self, t, changing, fired):
        """The error of an event iteration that does not settle: what kept changing."""
        names = ", ".join(f"`{self.model.STATES[i]}`" for i in changing)
        whens = ", ".join(f"`{self.whens[k][0]}`" for k in fired)
        place = self.whens[fired[0]][1] if fired else self.equations[0][2] \
            if self.equations else None
        raise EventError(f"the event iteration does not settle in {EVENT_ROUNDS} rounds: "
                         f"{names} keep changing" + (f" ({whens} keep firing)" if whens else ""),
                         place, t)


def integrate(loop: EventLoop, rhs, x0, times, corners, method, step, rtol, atol, progress,
              history=None):
    """The states at `times` (len(times), n) of one member, with its events; a run that
    terminates fills the rest of the times with its last state, and returns where it ended.
    A model with delays keeps its past in `history` (a History), step by step."""
    if history is not None:
        corners = history.corners(corners, float(times[0]), float(times[-1]))
        if method not in integrators.FIXED and history.shortest is not None:
            step = min(step or np.inf, history.shortest)
    try:
        return _integrate(loop, rhs, x0, times, corners, method, step, rtol, atol, progress,
                          history)
    finally:
        support.release_modes()  # the recording evaluates every branch as it is


def _integrate(loop, rhs, x0, times, corners, method, step, rtol, atol, progress, history):
    start, stop = float(times[0]), float(times[-1])
    n = len(x0)
    out = np.full((len(times), n), np.nan)
    edges, sampled_at = loop.schedule(corners, start, stop)
    t = since = start
    x = loop.start(start, x0, edges[0], sampled_at.get(start, ()))
    if history is not None:
        history.begin(start, x)
    out[0] = x
    filled = 1
    f = lambda t_, y: np.asarray(rhs(t_, y[:, None]), dtype=float)[:, 0]  # noqa: E731

    def reappear(at: float) -> None:
        """A jump at `at` reappears each delay later: there the integration stops too."""
        for later in history.later(at, stop) if history is not None else ():
            if later not in edges:
                bisect.insort(edges, later)

    k = 0
    while k < len(edges):
        edge = edges[k]
        while t < edge and loop.terminated is None:
            t, x, filled = _until_event(loop, f, t, x, edge, times, out, filled, method, step,
                                        rtol, atol, progress, history)
            if t < edge and history is not None:  # an event at t
                reappear(t)
                if edges[k] != edge:
                    break  # it reappears before the edge: stop there first
        if loop.terminated is not None:
            break
        if t < edge:
            continue
        if edge < stop or edge in sampled_at:
            count = len(loop.log)
            x = loop.time_event(edge, x, since, edges[min(k + 1, len(edges) - 1)],
                                sampled_at.get(edge, ()))
            at = np.searchsorted(times, edge)
            if len(loop.log) > count and at < len(times) and times[at] == edge:
                out[at] = x  # right-continuous: the value after the event
            if history is not None and len(loop.log) > count:
                history.jump(edge, x)
                reappear(edge)
        since = edge
        k += 1
    end = t
    if loop.terminated is not None:
        out[filled:] = x
    return out, end


def _until_event(loop, f, t, x, edge, times, out, filled, method, h, rtol, atol, progress,
                 history=None):
    """Integrate from t toward `edge` until an event (handled here) or the edge: (t, x,
    rows filled). The branches of the `if`s stay as the last event left them until then."""
    g, before = loop.state(loop.after(t, edge), x)
    steps = _steps(f, t, x, edge, method, h, rtol, atol, loop.jacobian)
    for t_new, x_new, state_at in steps:
        step_from = t
        # a step onto the edge is compared just before it: what changes on the edge is the
        # time event's
        end = loop.before(edge, t) if t_new == edge else t_new
        # the crossings compared at the output times inside the step too (on its dense
        # output): a condition true for a while between the step's ends is not missed
        inside = times[(times > t) & (times < end)]
        for t_mid in list(inside) + [end]:
            x_mid = x_new if t_mid == t_new else state_at(t_mid)
            g_new, c_new = loop.state(t_mid, x_mid)
            changed = [i for i in loop.watched if crossed(g[i], g_new[i])]
            if changed:
                break
            g_new = last_side(g, g_new)
            if t_mid != t_new:
                g, before, t = g_new, c_new, t_mid
        if changed:
            t_event, first = _locate(loop, state_at, t, t_mid, changed, g, loop.tolerance)
            x_event = state_at(t_event)
            filled = _fill(times, out, filled, t_event, state_at, progress, inclusive=False)
            loop.branch_switched(t_event, x_event, first)
            x_fired = loop.fire_logged(t_event, x_event, before)
            if history is not None:
                history.step(step_from, t_event, state_at)
                history.jump(t_event, x_fired)
            if filled < len(times) and times[filled] == t_event:
                out[filled] = x_fired
                filled += 1
            return t_event, x_fired, filled
        filled = _fill(times, out, filled, t_new, state_at, progress, inclusive=True)
        if history is not None:
            history.step(step_from, t_new, state_at)
        t, x, g, before = t_new, x_new, last_side(g, g_new), c_new
    return t, x, filled


def _locate(loop, state_at, a, b, changed, g_a, tolerance):
    """(t, i): the earliest time in (a, b] where one of the `changed` crossings changes sign
    (the end of a bracket no longer than `tolerance`, where the sign has changed), and which."""
    best, first = b, changed[0]
    for i in changed:
        lo, hi = a, best
        if not crossed(g_a[i], loop.crossings(hi, state_at(hi))[i]):
            continue  # it changes sign only after an earlier crossing
        while hi - lo > tolerance:
            mid = (lo + hi) / 2
            if crossed(g_a[i], loop.crossings(mid, state_at(mid))[i]):
                hi = mid
            else:
                lo = mid
        if hi < best or i == changed[0]:
            best, first = hi, i
    return best, first


def corner_times(model, p, s) -> list[float]:
    """The instants where a source of the model has a corner within the run, every member's."""
    return sorted({float(c) for item in model.corners(p, s.start, s.stop) for c in np.ravel(item)})


def started(model, evaluate, p, s, x0) -> np.ndarray:
    """The state after the start instant's event iteration (the discrete equations, `when
    initial()`, the samples of the start), as the first row of a run has it: where an analysis
    holds the discrete variables."""
    loop = EventLoop(model, lambda t, x, want: evaluate(t, x, want), p, s)
    edges, sampled_at = loop.schedule(corner_times(model, p, s), s.start, s.stop)
    return loop.start(s.start, np.array(x0, dtype=float).ravel(), edges[0],
                      sampled_at.get(s.start, ()))


def crossed(before: float, after: float) -> bool:
    """A crossing function has crossed 0: strictly to the other side. Exactly 0 is not across
    yet (`a < b` is still false where a = b): the event lies where the relation has changed."""
    return (before > 0 and after < 0) or (before < 0 and after > 0) or (before == 0 and after != 0)


def last_side(g, g_new):
    """The crossing values to compare the next ones with: where one is exactly 0, the side it
    was on before."""
    return np.where(g_new != 0, g_new, g)


def _fill(times, out, filled, until, state_at, progress, inclusive):
    while filled < len(times) and (times[filled] < until or inclusive and times[filled] == until):
        out[filled] = state_at(times[filled])
        if progress is not None:
            progress(times[filled])
        filled += 1
    return filled


def _steps(f, t, x, edge, method, h, rtol, atol, jacobian=None):
    """Accepted steps from t toward edge: (t, x, the state as a function of time on the step)."""
    if method in ("euler", "rk4"):
        while t < edge:
            dt = min(h, edge - t)
            start_t, start_x = t, x

            def state_at(tau, start_t=start_t, start_x=start_x):
                return _fixed_step(f, start_t, start_x, tau - start_t, method)

            t = edge if edge - t <= h else t + dt
            x = state_at(t)
            yield t, x, state_at
        return
    import scipy.integrate  # deferred: 0.5 s to import, and only a run needs it

    options = {"max_step": h} if h else {}
    if jacobian is not None and method != "rk45":
        options["jac"] = jacobian
    solver = getattr(scipy.integrate, integrators.SCIPY_METHODS[method])(
        f, t, x, edge, rtol=rtol, atol=atol, **options)
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            raise ModelError(f"the integrator ({method}) failed: {message}", None, solver.t)
        integrators.statistics["steps"] += 1
        dense = solver.dense_output()
        end_t, end_x = solver.t, solver.y.copy()
        yield end_t, end_x, (lambda tau, dense=dense, end_t=end_t, end_x=end_x:
                             end_x if tau == end_t else dense(tau))


def _fixed_step(f, t, x, dt, method):
    if dt <= 0:
        return x
    if method == "euler":
        return x + dt * f(t, x)
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(np.nextafter(t + dt, t), x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
