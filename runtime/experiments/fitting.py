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


@model_faults
def fit(model, times: np.ndarray, data: dict[str, np.ndarray], parameters: list[Parameter],
        fixed: dict, backend: str | None = None) -> Fit:
    """Fit `parameters` so that the recorded columns match `data` (column -> values at
    `times`), the other parameters at `fixed` or their defaults."""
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
    solution = least_squares(lambda theta: residuals_of(simulate(theta)), start,
                             bounds=(low, high), x_scale=scale, diff_step=DIFF_STEP,
                             method="trf")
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
    return Fit(parameters, solution.x, errors, columns, rms,
               float(np.sqrt(np.mean(solution.fun ** 2))), count[0], final,
               {c: (times, data[c]) for c in columns})
