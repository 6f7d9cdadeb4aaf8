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
        t = t0 + _phase(t, period, t0)
    up = ramp(t, t0, t0 + rise)
    t2 = t0 + rise + hold
    down = ramp(t, t2, t2 + fall)
    return up - down


def trapezoid_slope(t, t0, rise, hold, fall, period):
    """d/dt of the periodic trapezoid."""
    tau = t0 + _phase(t, period, t0)
    t2 = t0 + rise + hold
    return ramp_slope(tau, t0, t0 + rise) - ramp_slope(tau, t2, t2 + fall)


def pulse(t, width, period, t0):
    """1 for `width` seconds in each period from t0, else 0 (0 before t0)."""
    phase = _phase(t, period, t0)
    return np.where((phase >= 0) & (phase < width), 1.0, 0.0) if _is_array(phase, width) else \
        (1.0 if 0 <= phase < width else 0.0)


def sawtooth(t, period, t0):
    """From 0 up to 1 in each period from t0 (0 before t0)."""
    phase = _phase(t, period, t0)
    return np.maximum(phase, 0.0) / period if _is_array(phase) else max(phase, 0.0) / period


# The phase within a period is rounded to the corner when it is this close (relative to the
# period): the integrators stop on the corners, and there the source must have its new value.
_CORNER = 1e-12


def _phase(t, period, t0):
    """The time since the start of the current period; 0 before t0 (so that every periodic
    source is 0 there, whatever the start of the run)."""
    if _is_array(t, period, t0):
        t, period, t0 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (t, period, t0)))
        cycles = np.floor((t - t0) / period + _CORNER)
        return np.where(t < t0, -np.inf, np.maximum(t - t0 - cycles * period, 0.0))
    if t < t0:
        return -math.inf
    cycles = math.floor((t - t0) / period + _CORNER)
    return max(t - t0 - cycles * period, 0.0)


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
        t0, rise, hold, fall = args[1:5]
        once = [0.0, rise, rise + hold, rise + hold + fall]
        if len(args) == 6:
            return _periodic(once, args[5], t0, start, stop)
        return [t0 + c for c in once]
    if name == "pulse":
        width, period, t0 = args[1:]
        return _periodic([0.0, width], period, t0, start, stop)
    if name == "sawtooth":
        period, t0 = args[1:]
        return _periodic([0.0], period, t0, start, stop)
    return []


def _periodic(offsets, period, t0, start, stop):
    if not (period > 0) or math.isinf(stop):
        return [t0 + c for c in offsets]
    first = max(0, math.floor((start - t0) / period))
    last = math.floor((stop - t0) / period) + 1
    return [t0 + k * period + c for k in range(first, last) for c in offsets
            if start <= t0 + k * period + c <= stop]


def _is_array(*values) -> bool:
    return any(isinstance(v, np.ndarray) for v in values)
