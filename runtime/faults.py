"""Arithmetic faults of a model's own equations (a division by zero, an overflow, a value
outside a function's domain), raised by the generated code on plain floats, told as the
model's errors: the equation, its place, the time and the values it read."""

from __future__ import annotations

import functools
import linecache
import re
from contextlib import contextmanager

import numpy as np

from . import model_api
from .errors import ModelError

KINDS = {ZeroDivisionError: "division by zero", OverflowError: "a number too large for a float"}
_ASSIGNED = re.compile(r"\s*([A-Za-z_]\w*)(?:\s*,\s*[A-Za-z_]\w*)*\s*=[^=]")
_WORD = re.compile(r"\b[A-Za-z_]\w*\b")
_DIVISOR = re.compile(r"/\s*\(*\s*([A-Za-z_]\w*)\b(?!\s*\()")


def kind_of(exc: BaseException) -> str | None:
    """What the fault is, in the user's words, or None where `exc` is no arithmetic fault."""
    for cls, text in KINDS.items():
        if isinstance(exc, cls):
            return text
    if isinstance(exc, ValueError) and "math domain error" in str(exc):
        return "a value outside the function's domain (the logarithm or square root of a " \
            "negative number, the arc sine of more than 1, ...)"
    return None


def model_fault(exc: BaseException, model) -> ModelError | None:
    """The ModelError of an arithmetic fault that the generated code of `model` raised, or None
    where it did not raise it."""
    kind = kind_of(exc)
    if kind is None:
        return None
    frames = []
    tb = exc.__traceback__
    while tb is not None:
        if tb.tb_frame.f_globals is vars(model):
            frames.append(tb)
        tb = tb.tb_next
    if not frames:
        return None
    inner = frames[-1]
    frame = inner.tb_frame
    line = linecache.getline(frame.f_code.co_filename, inner.tb_lineno).split("#")[0]
    time = next((f.tb_frame.f_locals["t"] for f in reversed(frames)
                 if isinstance(f.tb_frame.f_locals.get("t"), (int, float))), None)
    names = {**model.NAMES, **model.PARAMETER_NAMES}
    parameters = set(model.PARAMETER_NAMES)
    place, where = None, ""
    assigned = _ASSIGNED.match(line)
    if assigned and assigned.group(1) in model.PLACES:
        place = model.PLACES[assigned.group(1)]
        where = f" in the equation of `{names.get(assigned.group(1), assigned.group(1))}`"
    elif assigned and assigned.group(1) in model.PARAMETER_PLACES:
        place = model.PARAMETER_PLACES[assigned.group(1)]
        where = f" in the default of `{names.get(assigned.group(1), assigned.group(1))}`"
    block = re.fullmatch(r"block_(\d+)(_floats)?", frame.f_code.co_name)
    info = model_api.block_info(model, int(block.group(1))) if block else None
    if info is not None:
        place = place or (info.places[0] if info.places else None)
        where = where or f" in loop block {info.number}"
    read = []
    right = line[assigned.end() - 1:] if assigned else line
    for word in dict.fromkeys(_WORD.findall(right)):
        value = frame.f_locals.get(word)
        if word in names and isinstance(value, (int, float)) and not isinstance(value, bool):
            read.append((names[word], float(value), word in parameters))
    values = ", ".join(f"{name} = {value:.6g}" for name, value, _ in read)
    message = f"{kind}{where}" + (f" ({values})" if values else "")
    divisors = set(_DIVISOR.findall(right))
    zero = [names[w] for w in divisors if w in parameters and frame.f_locals.get(w) == 0]
    if isinstance(exc, ZeroDivisionError) and zero:
        message += f": parameter `{zero[0]}` = 0 makes it meaningless; give it another value"
    elif info is not None and any(v == 0 for n, v, _ in read if n in info.tears):
        tear = next(n for n, v, _ in read if n in info.tears and v == 0)
        message += (f": Newton's method for the block starts at `{tear}` = 0, where the "
                    f"equation cannot be evaluated; give `{tear}` an `init` near its solution")
    return ModelError(message, place, time)


class _Namespace:
    """A generated module seen through its globals (vars() of it is they)."""

    def __init__(self, namespace: dict):
        self.__dict__ = namespace


def fault_of(exc: BaseException, namespace: dict) -> BaseException:
    """The ModelError of an arithmetic fault the generated module of `namespace` (its
    globals) raised where no run catches it: its parameters' defaults (`1e200^2`); else
    `exc` itself."""
    return model_fault(exc, _Namespace(namespace)) or exc


@contextmanager
def told_as_model_errors(model):
    """A context in which the arithmetic faults of `model`'s code are raised as ModelErrors."""
    try:
        yield
    except (ArithmeticError, ValueError) as exc:
        fault = model_fault(exc, model)
        if fault is None:
            raise
        raise fault from None


def model_faults(function):
    """`function(model, ...)` with the arithmetic faults of the model's code raised as
    ModelErrors at their equations, and numpy's warnings of them silenced: a fault is the
    model's error, never a warning that names a cached file."""
    @functools.wraps(function)
    def guarded(model, *args, **kwargs):
        with np.errstate(all="ignore"), told_as_model_errors(model):
            return function(model, *args, **kwargs)

    return guarded
