"""The time sources of the language; each takes the time explicitly and works on floats and on
numpy arrays alike."""

from __future__ import annotations

import bisect
import math

import numpy as np


def step(t, t0):
    """0 before t0, 1 from t0 on."""
    return np.where(np.asarray(t) >= t0, 1.0, 0.0) if _is_array(t, t0) else (1.0 if t >= t0 else 0.0)


def ramp(t, t0, t1):
    """0 before t0, linear to 1 at t1, then 1 (a step at t0 when t0 = t1)."""
    if _is_array(t, t0, t1):
        t, t0, t1 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (t, t0, t1)))
        width = t1 - t0
        with np.errstate(divide="ignore", invalid="ignore"):
            rising = np.where(width > 0, (t - t0) / np.where(width > 0, width, 1.0), 1.0)
        return np.where(t < t0, 0.0, np.where(t >= t1, 1.0, rising))
    if t < t0:
        return 0.0
    if t >= t1:
        return 1.0
    return (t - t0) / (t1 - t0)


def ramp_slope(t, t0, t1):
    """d ramp(t, t0, t1) / dt: 1/(t1 - t0) from t0 until t1, 0 elsewhere (and for a step)."""
    if _is_array(t, t0, t1):
        t, t0, t1 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (t, t0, t1)))
        inside = (t >= t0) & (t < t1)
        return np.where(inside, 1.0 / np.where(inside, t1 - t0, 1.0), 0.0)
    return 1.0 / (t1 - t0) if t0 <= t < t1 else 0.0


def trapezoid(t, t0, rise, hold, fall, period=None):
    """0, up to 1 during `rise`, 1 for `hold`, down to 0 during `fall`, then 0; with a period,
    the same again in every period from t0 (0 before t0)."""
    if period is not None:
        t0 = _cycle_start(t, period, t0)
    up = ramp(t, t0, t0 + rise)
    t2 = t0 + rise + hold
    down = ramp(t, t2, t2 + fall)
    return up - down


def trapezoid_slope(t, t0, rise, hold, fall, period):
    """d/dt of the periodic trapezoid."""
    t0 = _cycle_start(t, period, t0)
    t2 = t0 + rise + hold
    return ramp_slope(t, t0, t0 + rise) - ramp_slope(t, t2, t2 + fall)


def pulse(t, width, period, t0):
    """1 for `width` seconds in each period from t0, else 0 (0 before t0)."""
    start = _cycle_start(t, period, t0)
    if _is_array(t, start, width):
        return np.where((t >= start) & (t < start + width), 1.0, 0.0)
    return 1.0 if start <= t < start + width else 0.0


def sawtooth(t, period, t0):
    """From 0 up to 1 in each period from t0 (0 before t0)."""
    start = _cycle_start(t, period, t0)
    if _is_array(t, start):
        return np.where(t >= start, (t - start) / period, 0.0)
    return (t - start) / period if t >= start else 0.0


def _cycle_start(t, period, t0):
    """t0 + k*period, the start of the period t is in (t0 itself before t0). Computed exactly as
    the corners are, so that at a corner the source has its new value and one step of round-off
    before it, the old one: the integrators stop there and take the left limit."""
    if _is_array(t, period, t0):
        t, period, t0 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (t, period, t0)))
        k = np.maximum(np.floor((t - t0) / period), 0.0)
        k = np.where(t >= t0 + (k + 1) * period, k + 1, np.where(t < t0 + k * period, k - 1, k))
        return t0 + np.maximum(k, 0.0) * period
    k = max(math.floor((t - t0) / period), 0)
    if t >= t0 + (k + 1) * period:
        k += 1
    elif t < t0 + k * period and k > 0:
        k -= 1
    return t0 + k * period


def sine(t, f, phase):
    """sin(2*pi*f*t + phase), f in Hz, phase in rad."""
    return np.sin(2 * np.pi * f * t + phase)


def interp(x, xs, ys):
    """Piecewise-linear interpolation through the points (xs increasing; a value of xs given
    twice is a jump, right-continuous there), the end values outside."""
    if not _is_array(x, *xs, *ys):
        k = bisect.bisect_right(xs, x) - 1
        if k < 0:
            return float(ys[0])
        if k >= len(xs) - 1:
            return float(ys[-1])
        x0, x1 = xs[k], xs[k + 1]
        return ys[k] + (ys[k + 1] - ys[k]) * (x - x0) / (x1 - x0)
    k, x, X, Y = _segments(x, xs, ys)
    x0, x1, y0, y1 = _take(X, k), _take(X, k + 1), _take(Y, k), _take(Y, k + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        inside = y0 + (y1 - y0) * (x - x0) / np.where(x1 > x0, x1 - x0, 1.0)
    return np.where(x < X[0], Y[0], np.where(x >= X[-1], Y[-1], inside))


def interp_slope(x, xs, ys):
    """d interp(x, xs, ys)/dx: the slope of the segment x is in, 0 outside."""
    if not _is_array(x, *xs, *ys):
        k = bisect.bisect_right(xs, x) - 1
        if k < 0 or k >= len(xs) - 1 or xs[k + 1] == xs[k]:
            return 0.0
        return (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k])
    k, x, X, Y = _segments(x, xs, ys)
    x0, x1, y0, y1 = _take(X, k), _take(X, k + 1), _take(Y, k), _take(Y, k + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = (y1 - y0) / np.where(x1 > x0, x1 - x0, 1.0)
    return np.where((x < X[0]) | (x >= X[-1]) | (x1 <= x0), 0.0, slope)


def _segments(x, xs, ys):
    """The points as arrays of shape (n, batch) and, per member, the segment x is in."""
    x = np.asarray(x, dtype=float)
    X = np.array(np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in xs)))
    Y = np.array(np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in ys)))
    shape = np.broadcast_shapes(x.shape, X.shape[1:], Y.shape[1:])
    x = np.broadcast_to(x, shape)
    X = np.broadcast_to(X, (len(xs),) + shape)
    Y = np.broadcast_to(Y, (len(ys),) + shape)
    k = np.clip((X <= x).sum(axis=0) - 1, 0, len(xs) - 2)
    return k, x, X, Y


def _take(points, k):
    return np.take_along_axis(points, k[None, ...], axis=0)[0] if points.ndim > 1 else points[k]


def corners(name, args, start=-math.inf, stop=math.inf):
    """The times where a source's value or slope jumps, from start to stop: integrators must
    not step over them. Arguments that are arrays (a batch) give the corners of every member."""
    if name != "interp" and any(_is_array(a) for a in args[1:]):
        members = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args[1:]))
        out = set()
        for values in zip(*(m.ravel() for m in members)):
            out.update(corners(name, (None, *values), start, stop))
        return sorted(out)
    if name == "step":
        return [args[1]]
    if name == "ramp":
        return [args[1], args[2]]
    if name == "interp":
        return [float(v) for x in args[1] for v in np.ravel(x)]
    if name == "trapezoid":
        rise, hold, fall = args[2:5]

        def once(t0):  # as trapezoid() computes them
            t2 = t0 + rise + hold
            return [t0, t0 + rise, t2, t2 + fall]

        if len(args) == 6:
            return _periodic(once, args[5], args[1], start, stop)
        return once(args[1])
    if name == "pulse":
        width, period, t0 = args[1:]
        return _periodic(lambda base: [base, base + width], period, t0, start, stop)
    if name == "sawtooth":
        period, t0 = args[1:]
        return _periodic(lambda base: [base], period, t0, start, stop)
    return []


def _periodic(once, period, t0, start, stop):
    """The corners of every period from start to stop; `once(base)` gives those of the period
    that starts at base = t0 + k*period."""
    if not (period > 0) or math.isinf(stop):
        return once(t0)
    first = max(0, math.floor((start - t0) / period) - 1)
    last = math.floor((stop - t0) / period) + 1
    return [c for k in range(first, last + 1) for c in once(t0 + k * period)
            if start <= c <= stop]


def _is_array(*values) -> bool:
    return any(isinstance(v, np.ndarray) for v in values)
