"""The past of a run, for `delay(expr, T)`: the state on every accepted step as the
integrator's own interpolant, so that a delayed expression is the model itself evaluated at the
past instant, exact at the steps and as accurate as the integration between them.

Evaluating the model at a past instant computes its own delays too, which reach further back;
those (and only those: a delay of a delay) read the delayed expressions' values kept at the
steps' ends, by the cubic through the four nearest, so that no evaluation recurses through the
whole past.
"""

from __future__ import annotations

import bisect

import numpy as np

from ..errors import ModelError


class History:
    """The delays of one member's run: `times` their delay times, `places` where each is."""

    def __init__(self, times, places):
        self.times = [float(np.ravel(T)[0]) for T in times]
        for T, place in zip(self.times, places):
            if not T >= 0:
                raise ModelError(f"the delay time of `delay(...)` must not be negative, but it "
                                 f"is {T:g}", place)
        self.model = None  # the bound model, which computes the delayed expressions
        self.starts: list[float] = []  # where each piece begins, in order
        self.pieces: list[tuple[float, object]] = []  # (end, the state as a function of time)
        # the delayed expressions' values at the steps' ends (and after each event)
        self.kept_times: list[float] = []
        self.kept: list[list[float]] = []
        self.nested = False  # evaluating the model at a past instant
        self.last: tuple[float, list[float]] | None = None

    @property
    def shortest(self) -> float | None:
        """The shortest delay that is not 0: no step may be longer, so that every trial point
        of a step reads a past that is already integrated."""
        positive = [T for T in self.times if T > 0]
        return min(positive) if positive else None

    def share(self, other: "History") -> None:
        """Read the past of `other` (a run recorded after it was integrated)."""
        self.starts, self.pieces = other.starts, other.pieces
        self.kept_times, self.kept = other.kept_times, other.kept

    # ---- what the integration adds --------------------------------------------------------

    def begin(self, t: float, x) -> None:
        x = np.array(x, dtype=float).ravel()
        self.starts, self.pieces, self.last = [t], [(t, lambda tau: x)], None
        self.kept_times, self.kept = [t], [self._steady(t, x)]

    def step(self, a: float, b: float, state_at) -> None:
        """An accepted step from a to b, its state at any time between given by `state_at`."""
        self.starts.append(a)
        self.pieces.append((b, state_at))
        self.last = None
        self._keep(b, state_at(b))

    def jump(self, t: float, x) -> None:
        """The state after an event at t."""
        x = np.array(x, dtype=float).ravel()
        self.starts.append(t)
        self.pieces.append((t, lambda tau, x=x: x))
        self.last = None
        self._keep(t, x)

    def corners(self, corners, start: float, stop: float) -> list[float]:
        """The corners of a run with delays: each corner of the sources reappears each delay
        later, and so does the start (before it, a delayed value is held at its start value)."""
        out = set(corners)
        for T in self.times:
            out |= {c + T for c in list(corners) + [start] if T > 0 and c + T < stop}
        return sorted(out)

    def later(self, t: float, stop: float) -> list[float]:
        """Where a jump at t reappears: each delay later."""
        return [t + T for T in self.times if T > 0 and t + T < stop]

    # ---- what the model reads -------------------------------------------------------------

    def at(self, k: int, past, t, x):
        """Delayed expression k at the instant `past` (the model being evaluated at (t, x))."""
        past = float(np.ravel(past)[0])
        if self.nested:
            return self._kept_at(past)[k]
        if not self.pieces:  # before the run (the start problem): the expression now
            return self._steady(float(np.ravel(t)[0]), x)[k]
        if self.last is not None and self.last[0] == past:
            return self.last[1][k]
        past = max(past, self.starts[0])
        i = bisect.bisect_right(self.starts, past) - 1
        values = self._evaluate(past, self.pieces[i][1](past))
        self.last = (past, values)
        return values[k]

    def _steady(self, t: float, x) -> list[float]:
        """The delayed expressions where the past is the present (t, x), as before the start:
        a delay of a delay is the same value, so as many rounds as there are delays settle it."""
        kept = self.kept_times, self.kept
        values = [0.0] * len(self.times)
        try:
            for _ in self.times:
                self.kept_times, self.kept = [t], [values]
                values = self._evaluate(t, x)
        finally:
            self.kept_times, self.kept = kept
        return values

    def _evaluate(self, t: float, x) -> list[float]:
        outer, self.nested = self.nested, True
        try:
            values = self.model(t, [float(v) for v in np.ravel(x)], "delays")
        finally:
            self.nested = outer
        return [float(np.ravel(v)[0]) for v in values]

    def _keep(self, t: float, x) -> None:
        self.kept_times.append(t)
        self.kept.append(self._evaluate(t, x))

    def _kept_at(self, past: float) -> list[float]:
        if not self.kept:
            return [0.0] * len(self.times)
        i = bisect.bisect_right(self.kept_times, past)
        if i == 0:
            return self.kept[0]
        if i == len(self.kept):
            return self.kept[-1]
        if self.kept_times[i] == self.kept_times[i - 1]:
            return self.kept[i]
        # the cubic through the four kept instants around `past`, none across a jump
        lo, hi = i - 1, i
        while hi - lo < 3:
            if lo > 0 and self.kept_times[lo - 1] < self.kept_times[lo] and (
                    hi + 1 >= len(self.kept) or past - self.kept_times[lo - 1]
                    <= self.kept_times[hi + 1] - past):
                lo -= 1
            elif hi + 1 < len(self.kept) and self.kept_times[hi + 1] > self.kept_times[hi]:
                hi += 1
            else:
                break
        nodes = self.kept_times[lo:hi + 1]
        weights = [np.prod([(past - b) / (a - b) for b in nodes if b != a]) for a in nodes]
        return [sum(w * self.kept[lo + j][m] for j, w in enumerate(weights))
                for m in range(len(self.times))]
