"""Parameter fitting: least squares of recorded variables against measured columns.

A column of the data is matched by the name a run writes it under (`sv.z`, or `sv.z[Uamp=2]`
for a member of a family), so a family of curves in the spec fits several experiments at once.
Each column's residuals are divided by the spread of its data, so that a spool position in
metres and a pressure in pascals weigh alike."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..faults import model_faults
from ..simulation import read_settings, run

# The integration is tightened for a fit: the Jacobian is taken by differences of runs, and a
# difference step of DIFF_STEP must stand well above the integrator's error.
FIT_RTOL = 1e-8
DIFF_STEP = 1e-4
# A fit is told as unreliable where its residuals are this many times the data's own noise
# (estimated from the data: the spread of second differences), or where their signs run in
# fewer runs than chance allows by this many standard deviations (Wald-Wolfowitz): the model
# misses a structure of the data, and standard errors computed as if it did not mean nothing.
NOISE_RATIO = 3.0
RUNS_SIGMAS = 3.0


@dataclass
class Parameter:
    name: str
    start: float
    low: float = -np.inf
    high: float = np.inf


@dataclass
class Fit:
    parameters: list[Parameter]
    values: np.ndarray
    errors: np.ndarray  # standard errors, from the Jacobian at the solution
    columns: list[str]  # the data's columns that were fitted
    rms: dict[str, float]  # per column, in its own unit
    spread: float  # the rms of all residuals relative to each column's spread
    runs: int
    results: object  # the run at the fitted values
    data: dict  # column -> (times, values) of the data
    starts: list  # each start point tried and the cost it reached (the best first)
    warnings: list[str]  # why the standard errors are not to be trusted, if they are not

    @property
    def reliable(self) -> bool:
        return not self.warnings


@model_faults
def fit(model, times: np.ndarray, data: dict[str, np.ndarray], parameters: list[Parameter],
        fixed: dict, backend: str | None = None, starts: int = 1) -> Fit:
    """Fit `parameters` so that the recorded columns match `data` (column -> values at
    `times`), the other parameters at `fixed` or their defaults; from `starts` start points
    (the given one, then points spread within the bounds: start_points), the best kept."""
    from scipy.optimize import least_squares  # deferred: 0.5 s to import

    names = [p.name for p in parameters]
    p0 = model.parameters(fixed)
    s = read_settings(model, p0)
    if times[0] < s.start:
        raise ModelError(f"the data begin at t = {times[0]:g} s, before the run's start "
                         f"({s.start:g} s)")
    overrides = {"stop": float(times[-1]), "rtol": min(s.rtol, FIT_RTOL),
                 "atol": s.atol * min(1.0, FIT_RTOL / s.rtol)} if times[-1] > s.start else {}
    count = [0]

    def simulate(theta):
        count[0] += 1
        values = {**fixed, **dict(zip(names, (float(v) for v in theta)))}
        try:
            return run(model, values, backend=backend, settings=overrides, times=times)
        except ModelError as exc:
            at = ", ".join(f"{n} = {v:.6g}" for n, v in zip(names, theta))
            raise ModelError(f"{exc.message} (while fitting, at {at})", exc.place, exc.time,
                             exc.member) from None

    first = simulate([p.start for p in parameters])
    where = {}
    for record in first.series:
        for k, column in enumerate(first.column_names(record)):
            where[column] = (record, k)
    columns = [c for c in data if c in where]
    if not columns:
        raise ModelError("the data have none of the recorded columns: a run writes "
                         + ", ".join(f"`{c}`" for c in where))
    scales = {}
    for c in columns:
        finite = data[c][np.isfinite(data[c])]
        spread = float(np.std(finite)) if len(finite) > 1 else 0.0
        scales[c] = spread if spread > 0 else max(float(np.max(np.abs(finite), initial=0)),
                                                   1e-300)

    def residuals_of(results):
        parts = []
        for c in columns:
            record, k = where[c]
            measured = data[c]
            keep = np.isfinite(measured)
            parts.append((results.series[record][keep, k] - measured[keep]) / scales[c])
        return np.concatenate(parts)

    start = np.array([p.start for p in parameters], dtype=float)
    low = np.array([p.low for p in parameters])
    high = np.array([p.high for p in parameters])
    scale = np.where(start != 0, np.abs(start), 1.0)
    tried = []
    for point in start_points(start, low, high, starts):
        found = least_squares(lambda theta: residuals_of(simulate(theta)), point,
                              bounds=(low, high), x_scale=scale, diff_step=DIFF_STEP,
                              method="trf")
        tried.append((point, float(found.cost), found))
    tried.sort(key=lambda item: item[1])
    solution = tried[0][2]
    J = solution.jac
    m, n = J.shape
    sigma2 = float(np.sum(solution.fun ** 2)) / max(m - n, 1)
    try:
        covariance = np.linalg.inv(J.T @ J) * sigma2
        errors = np.sqrt(np.maximum(np.diag(covariance), 0))
    except np.linalg.LinAlgError:
        errors = np.full(n, np.inf)  # a parameter the data do not determine
    final = simulate(solution.x)
    rms = {}
    for c in columns:
        record, k = where[c]
        keep = np.isfinite(data[c])
        rms[c] = float(np.sqrt(np.mean((final.series[record][keep, k] - data[c][keep]) ** 2)))
    warnings = _doubts({c: data[c][np.isfinite(data[c])] for c in columns},
                       {c: final.series[where[c][0]][np.isfinite(data[c]), where[c][1]]
                        for c in columns})
    return Fit(parameters, solution.x, errors, columns, rms,
               float(np.sqrt(np.mean(solution.fun ** 2))), count[0], final,
               {c: (times, data[c]) for c in columns},
               [(point, cost) for point, cost, _ in tried], warnings)


def start_points(start, low, high, count: int) -> list[np.ndarray]:
    """The given start, then count - 1 points spread over the box of the bounds (evenly in
    each coordinate, the coordinates shuffled against each other, the same every time): on a
    log scale where a bound pair spans more than a decade above 0; where a parameter has no
    bounds, from a tenth to ten times its start."""
    points = [np.array(start, dtype=float)]
    if count <= 1:
        return points
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(low), low, np.where(start != 0, start / 10, -1.0))
    hi = np.where(np.isfinite(high), high, np.where(start != 0, start * 10, 1.0))
    lo, hi = np.minimum(lo, hi), np.maximum(lo, hi)
    logarithmic = (lo > 0) & (hi > 10 * lo)
    k = count - 1
    for j in range(k):
        point = np.empty(len(start))
        for i in range(len(start)):
            u = (rng.permutation(k)[j] + 0.5) / k
            point[i] = np.exp(np.log(lo[i]) + u * (np.log(hi[i]) - np.log(lo[i]))) \
                if logarithmic[i] else lo[i] + u * (hi[i] - lo[i])
        points.append(np.clip(point, low, high))
    return points


def _doubts(measured: dict, computed: dict) -> list[str]:
    """Why a fit's residuals say the model misses the data (see NOISE_RATIO, RUNS_SIGMAS)."""
    out = []
    for c, y in measured.items():
        r = computed[c] - y
        if len(y) < 8:
            continue
        noise = float(np.std(np.diff(y, 2))) / np.sqrt(6)  # white noise: var(d2) = 6 var
        rms = float(np.sqrt(np.mean(r ** 2)))
        if noise > 0 and rms > NOISE_RATIO * noise:
            out.append(f"{c}: the residuals are {rms / noise:.3g} times the data's noise "
                       f"({noise:.3g}, from the data's second differences)")
            continue
        signs = r[r != 0] > 0
        n1, n2 = int(signs.sum()), int((~signs).sum())
        if n1 and n2:
            runs = 1 + int(np.count_nonzero(signs[1:] != signs[:-1]))
            mean = 2 * n1 * n2 / (n1 + n2) + 1
            var = (mean - 1) * (mean - 2) / (n1 + n2 - 1)
            z = (runs - mean) / np.sqrt(var) if var > 0 else 0.0
            if z < -RUNS_SIGMAS:
                out.append(f"{c}: the residuals keep their sign in long runs ({runs} runs where "
                           f"chance gives {mean:.0f} +- {np.sqrt(var):.0f}): the model misses a "
                           "structure of the data")
    return out
