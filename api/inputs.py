"""What a user gives a model, checked where the command line and the API take it: parameter
values (`--set`, `run(**values)`), the points of the analyses (`--at`) and measured data
(`--data`). A wrong name or value is a SpecError that says what would be right."""

from __future__ import annotations

import csv
import math

import numpy as np

from .compiler.diagnostics import Diagnostic, Span, SpecError, did_you_mean, error
from .compiler.front.builtins import METHODS
from .compiler.front.units import DISPLAY_UNITS, dimension_of_text
from .runtime import model_api
from .runtime.errors import ModelError
from .runtime.simulation import read_settings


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
        if name in module.TYPES:
            _typed_value(name, module.TYPES[name], value)
        if name in module.CONSTANTS:
            raise error(f"--set {name}: `{name}` is a constant, fixed when compiling; only "
                        "parameters can be set (declare it as a `param`)")
        if name not in settable and f"{name}[1]" in settable:
            raise error(f"--set {name}: `{name}` is an array of {module.ARRAYS[name]} "
                        f"parameters; set its elements one by one (`--set {name}[1]=...`)")
        if name not in settable:
            raise error(f"--set {name}: no parameter{' or goal input' if goal_inputs else ''} "
                        f"named `{name}` in `{module.COMPONENT}`"
                        + did_you_mean(name, settable))
    missing = [_unset(name, *places) for name, places in module.REQUIRED.items()
               if name not in values]
    if missing:
        raise SpecError(missing)


def _typed_value(name: str, kind: str, value) -> None:
    """An Integer parameter takes a whole number written without a point (a Python int), a
    Boolean true, false, 1 or 0."""
    if kind == "Boolean" and not (isinstance(value, (bool, np.bool_)) or (
            isinstance(value, (int, np.integer)) and value in (0, 1))):
        raise error(f"--set {name}: `{name}` is a Boolean; give it true, false, 1 or 0, not "
                    f"{_shown(value)}")
    if kind == "Integer" and (isinstance(value, (bool, np.bool_))
                              or not isinstance(value, (int, np.integer))):
        raise error(f"--set {name}: `{name}` is an Integer, and {_shown(value)} is "
                    f"{'a Boolean' if isinstance(value, (bool, np.bool_)) else 'a Real'}; give "
                    "a whole number without a point")


def _shown(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    return f"`{value}`"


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


# the `simulate` settings a run takes from the command line (`--stop 10`) or the API
# (`run(stop=10)`), with their types; `record` and `backend` have their own flags
RUN_SETTINGS = {"start": float, "stop": float, "output": float, "method": str, "step": float,
                "rtol": float, "atol": float, "eventtol": float, "maxevents": int}


def check_settings(module, settings: dict, flag) -> dict:
    """A run's settings as a user gives them, checked against the model's own (a `stop`
    before `start`, a negative `rtol`): `flag(name)` names each in an error (`--rtol -1`).
    Raises SpecError."""
    for name, value in settings.items():
        if name not in RUN_SETTINGS:
            raise error(f"{flag(name)}: no setting `{name}`; the settings are "
                        + ", ".join(f"`{n}`" for n in RUN_SETTINGS)
                        + did_you_mean(name, RUN_SETTINGS))
        kind = RUN_SETTINGS[name]
        if kind is str and not isinstance(value, str) or kind is not str and (
                isinstance(value, (bool, str)) or not isinstance(value, (int, float))
                or kind is int and value != int(value)):
            raise error(f"{flag(name)}: the setting `{name}` takes "
                        + {str: "a name", int: "a whole number", float: "a number"}[kind])
        if kind is float and not math.isfinite(value):
            raise error(f"{flag(name)}: the value must be a finite number")
    if "method" in settings and settings["method"] not in METHODS:
        raise error(f"{flag('method')}: the method is one of " + ", ".join(METHODS)
                    + did_you_mean(settings["method"], METHODS))
    if "maxevents" in settings and settings["maxevents"] < 1:
        raise error(f"{flag('maxevents')}: at least 1")
    p = module.parameters({n: 0.0 for n in module.REQUIRED})
    try:
        read_settings(module, p, settings, {n: flag(n) for n in settings})
    except ModelError as exc:
        if exc.place is not None:  # about a setting of the `simulate` block: told there
            raise
        raise error(exc.message) from None
    return settings


def parse_inputs(items) -> dict[str, str]:
    """`--input NAME=FILE.csv[:COLUMN]` items: name -> "FILE.csv[:COLUMN]"."""
    out = {}
    for item in items:
        name, sep, table = (part.strip() for part in item.partition("="))
        if not sep or not name or not table:
            raise error(f"--input `{item}`: write it as NAME=FILE.csv or NAME=FILE.csv:COLUMN")
        if name in out:
            raise error(f"--input {name}: given twice")
        out[name] = table
    return out


def check_display(module, items, flag: str = "--display") -> dict:
    """`--display NAME=UNIT` items: name -> (unit, size, zero), each NAME recorded (or a
    parameter: a swept one is an axis of --plot3d) and its unit's dimension that of the
    display unit."""
    out = {}
    for item in items:
        name, sep, unit = (part.strip() for part in item.partition("="))
        if not sep or not name or not unit:
            raise error(f"{flag} `{item}`: write it as NAME=UNIT (sv.z=mm)")
        if unit not in DISPLAY_UNITS:
            raise error(f"{flag} {name}={unit}: `{unit}` is not a display unit; they are "
                        + " ".join(DISPLAY_UNITS) + did_you_mean(unit, DISPLAY_UNITS))
        if name not in module.RECORD and name not in module.SETTABLE:
            raise error(f"{flag} {name}={unit}: `{name}` is not recorded by this run"
                        + did_you_mean(name, module.RECORD))
        si, size, zero = DISPLAY_UNITS[unit]
        own = module.UNITS.get(name)
        if own is None or dimension_of_text(own) != dimension_of_text(si):
            raise error(f"{flag} {name}={unit}: `{name}` is "
                        + (f"in {own}" if own else "without a unit")
                        + f", and {unit} measures {si}")
        out[name] = (unit, size, zero)
    return out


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
