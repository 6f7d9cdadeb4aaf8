"""The time sources of the language; each takes the time explicitly and works on floats and on
numpy arrays alike."""

from __future__ import annotations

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


def trapezoid(t, t0, rise, hold, fall):
    """0, up to 1 during `rise`, 1 for `hold`, down to 0 during `fall`, then 0."""
    up = ramp(t, t0, t0 + rise)
    t2 = t0 + rise + hold
    down = ramp(t, t2, t2 + fall)
    return up - down


def sine(t, f, phase):
    """sin(2*pi*f*t + phase), f in Hz, phase in rad."""
    return np.sin(2 * np.pi * f * t + phase)


def corners(name, args):
    """The times where a source's slope jumps: integrators must not step over them."""
    if name == "step":
        return [args[1]]
    if name == "ramp":
        return [args[1], args[2]]
    if name == "trapezoid":
        t0, rise, hold, fall = args[1:]
        return [t0, t0 + rise, t0 + rise + hold, t0 + rise + hold + fall]
    return []


def _is_array(*values) -> bool:
    return any(isinstance(v, np.ndarray) for v in values)
