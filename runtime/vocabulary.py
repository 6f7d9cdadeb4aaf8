"""The built-in functions, sources and constants of the language, one row each, with how every
backend spells them: the symbolic layer's sympy function, the generated code's numpy function
(on arrays) and its float counterpart (`math`, Python's own), and the CasADi function the
native backend's tracer calls (CasADi prints the FMU's C from it).

One table, read by the compiler's checks (arity), its symbolic layer and printers, and the
tracer: a function added here is known to every backend at once, and no two backends can spell
one function two ways.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Builtin:
    least: int  # arguments, at least
    most: int | None  # at most (None: no bound)
    sympy: str | None  # the sympy function (None: the symbolic layer rewrites it)
    numpy: str | None  # `np.<numpy>` in the generated code, on arrays
    math: str | None  # its spelling on floats (None: the printer's own rewriting of a call)
    casadi: str | None  # `casadi.<casadi>` in the tracer
    language: bool = True  # a spec may call it (else only the printed code does)


def _one(sympy, numpy, math_, casadi, language=True) -> Builtin:
    return Builtin(1, 1, sympy, numpy, math_, casadi, language)


FUNCTIONS: dict[str, Builtin] = {
    "sin": _one("sin", "sin", "math.sin", "sin"),
    "cos": _one("cos", "cos", "math.cos", "cos"),
    "tan": _one("tan", "tan", "math.tan", "tan"),
    "asin": _one("asin", "arcsin", "math.asin", "asin"),
    "acos": _one("acos", "arccos", "math.acos", "acos"),
    "atan": _one("atan", "arctan", "math.atan", "atan"),
    "sinh": _one("sinh", "sinh", "math.sinh", "sinh"),
    "cosh": _one("cosh", "cosh", "math.cosh", "cosh"),
    "tanh": _one("tanh", "tanh", "math.tanh", "tanh"),
    "exp": _one("exp", "exp", "math.exp", "exp"),
    "log": _one("log", "log", "math.log", "log"),
    "log10": _one(None, None, None, None),  # log(x)/log(10)
    "sqrt": _one("sqrt", "sqrt", "math.sqrt", "sqrt"),
    "abs": _one("Abs", "abs", "abs", "fabs"),
    "sign": _one("sign", "sign", "rt.fsign", "sign"),
    "atan2": Builtin(2, 2, "atan2", "arctan2", "math.atan2", "atan2"),
    "min": Builtin(2, None, "Min", "minimum", None, "fmin"),
    "max": Builtin(2, None, "Max", "maximum", None, "fmax"),
    "noEvent": _one(None, None, None, None),  # the relations inside are not watched
    # Integers (language v3): integer(x) is the largest Integer not above x; div and mod are
    # Modelica's, written by the symbolic layer with floor, sign and abs, so that every
    # backend computes them from one spelling: div(a, b) = sign(a/b)*floor(abs(a/b)) (the
    # quotient truncated toward zero), mod(a, b) = a - floor(a/b)*b
    "integer": _one("floor", "floor", "math.floor", "floor"),
    "div": Builtin(2, 2, None, None, None, None),
    # delay(expr, T): expr at time - T, from the run's history (the symbolic layer's `delay`)
    "delay": Builtin(2, 2, None, None, None, None),
    "mod": Builtin(2, 2, None, None, None, None),
    # what the symbolic layer's inverses and the printer write besides
    "asinh": _one("asinh", "arcsinh", "math.asinh", "asinh", language=False),
    "atanh": _one("atanh", "arctanh", "math.atanh", "atanh", language=False),
    "where": Builtin(3, 3, None, "where", None, "if_else", language=False),
    "and": Builtin(2, 2, None, "logical_and", None, "logic_and", language=False),
    "or": Builtin(2, 2, None, "logical_or", None, "logic_or", language=False),
    "not": _one(None, "logical_not", None, "logic_not", language=False),
}

# the time sources (their first argument is the time): runtime/sources.py computes them on
# floats and arrays, the tracer on CasADi symbols, the symbolic layer knows their derivatives
SOURCES: dict[str, tuple[int, int]] = {
    "step": (2, 2),        # step(t, t0)
    "ramp": (3, 3),        # ramp(t, t0, t1)
    "trapezoid": (5, 6),   # trapezoid(t, t0, rise, hold, fall[, period])
    "sine": (3, 3),        # sine(t, f, phase)
    "pulse": (4, 4),       # pulse(t, width, period, t0)
    "sawtooth": (3, 3),    # sawtooth(t, period, t0)
}

# functions of arrays and files: interp(x, xs, ys), table(t, "file.csv", "column")
TABLES: dict[str, tuple[int, int]] = {"interp": (3, 3), "table": (3, 3)}

# name -> (value, the generated code's on arrays, on floats)
CONSTANTS: dict[str, tuple[float, str, str]] = {
    "pi": (math.pi, "np.pi", "math.pi"),
    "e": (math.e, "np.e", "math.e"),
}


def numpy_spellings() -> dict[str, str]:
    """sympy function name -> the generated code's call, `np.<name>`."""
    return {b.sympy: f"np.{b.numpy}" for b in FUNCTIONS.values() if b.sympy and b.numpy}


def float_spellings() -> dict[str, str]:
    """numpy name in the generated code -> its spelling on floats."""
    out = {b.numpy: b.math for b in FUNCTIONS.values() if b.numpy and b.math}
    out.update({name: on_floats for name, (_, _, on_floats) in CONSTANTS.items()})
    return out


def casadi_spellings() -> dict[str, str]:
    """numpy name in the generated code -> the CasADi function the tracer calls for it."""
    return {b.numpy: b.casadi for b in FUNCTIONS.values() if b.numpy and b.casadi}
