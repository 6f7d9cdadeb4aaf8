"""What a user gives a model, checked where the command line and the API take it: parameter
values (`--set`, `run(**values)`), the points of the analyses (`--at`) and measured data
(`--data`). A wrong name or value is a SpecError that says what would be right."""

from __future__ import annotations

import csv
import math

import numpy as np

from .compiler.diagnostics import Diagnostic, Span, SpecError, did_you_mean, error
from .runtime import model_api


def check_sets(module, values: dict, goal_inputs=()):
    """Parameter values given on the command line or to the API: known names, with finite
    numbers."""
    if not isinstance(values, dict):
        raise error(f"the values are a dict of parameter names to numbers, not a "
                    f"{type(values).__name__}")
    settable = set(module.SETTABLE) | set(goal_inputs)
    for name, value in values.items():
        if not isinstance(name, str):
            raise error(f"a parameter is named by a string, not by {name!r}")
        try:
            numbers = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            numbers = None
        if numbers is None or numbers.ndim or not np.isfinite(numbers):
            raise error(f"--set {name}: the value must be a finite number, not {value!r} (a "
                        "family of values is a `sweep` of the `simulate` block)")
        if name in module.CONSTANTS:
            raise error(f"--set {name}: `{name}` is a constant, fixed when compiling; only "
                        "parameters can be set (declare it as a `param`)")
        if name not in settable:
            raise error(f"--set {name}: no parameter{' or goal input' if goal_inputs else ''} "
                        f"named `{name}` in `{module.COMPONENT}`"
                        + did_you_mean(name, settable))
    missing = [_unset(name, *places) for name, places in module.REQUIRED.items()
               if name not in values]
    if missing:
        raise SpecError(missing)


def _unset(name: str, declared, instance) -> Diagnostic:
    """A parameter that nothing gives a value, at its declaration (and at the instance that
    could give it one)."""
    local = name.rpartition(".")[2]
    notes = []
    if instance is not None:
        owner = name.rpartition(".")[0]
        notes.append((f"the instance `{owner}` gives it none: write `({local} = ...)` after "
                      f"its name", Span.at(instance)))
    return Diagnostic("error", f"parameter `{name}` has no default and no value; give it one "
                      f"with --set {name}=VALUE", Span.at(declared), tuple(notes))


def user_parameters(model) -> list[str]:
    return [n for n in model.SETTABLE if not model_api.is_bench_parameter(n)]


def check_at(model, at: dict, flag: str = "--at") -> dict:
    """`--at NAME=VALUE`: NAME a parameter or an input of the bench."""
    names = user_parameters(model) + list(model.INPUTS)
    for name in at:
        if name in model.CONSTANTS:
            raise error(f"{flag} {name}: `{name}` is a constant, fixed when compiling; only "
                        "parameters and inputs take values here")
        if name not in names:
            raise error(f"{flag} {name}: no parameter or input named `{name}` in "
                        f"`{model.COMPONENT}`" + did_you_mean(name, names))
    missing = [n for n in model.REQUIRED if n not in at]
    if missing:
        raise error(f"parameter `{missing[0]}` has no default and no value; give it one with "
                    f"{flag} {missing[0]}=VALUE")
    return at


def read_data(path: str):
    """(times, {column: values}) of a CSV with a `time` column; empty cells are missing."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as exc:
        raise error(f"--data {path}: cannot read it: {exc.strerror}") from None
    if not rows or "time" not in [h.strip() for h in rows[0]]:
        raise error(f"--data {path}: the first line names the columns, and one of them is "
                    "`time`")
    header = [h.strip() for h in rows[0]]
    table = []
    for number, row in enumerate(rows[1:], start=2):
        if not any(cell.strip() for cell in row):
            continue
        if len(row) != len(header):
            raise error(f"--data {path}:{number}: {len(row)} cells where the header has "
                        f"{len(header)}")
        try:
            table.append([float(c) if c.strip() else math.nan for c in row])
        except ValueError:
            bad = next(c for c in row if c.strip() and not _is_number(c))
            raise error(f"--data {path}:{number}: `{bad}` is not a number") from None
    if not table:
        raise error(f"--data {path}: no rows of data")
    values = np.array(table)
    t = values[:, header.index("time")]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise error(f"--data {path}: the times must be numbers that increase from row to row")
    return t, {h: values[:, i] for i, h in enumerate(header) if h != "time"}


def _is_number(text: str) -> bool:
    try:
        float(text)
        return True
    except ValueError:
        return False
