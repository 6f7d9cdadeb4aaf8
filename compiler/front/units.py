"""Units: the vocabulary of the contract, turned into dimensions (exponents of the SI base units).

A unit is for checking only; it never rescales a number. So only unprefixed SI units are
accepted (and `kg`), and a prefixed or foreign unit is an error that says what to write.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction

from . import syntax as ast
from ..diagnostics import Reporter

BASE = ("m", "kg", "s", "A", "K", "mol", "cd")


@dataclass(frozen=True)
class Dim:
    exponents: tuple[Fraction, ...] = (Fraction(0),) * 7

    def __mul__(self, other: "Dim") -> "Dim":
        return Dim(tuple(a + b for a, b in zip(self.exponents, other.exponents)))

    def __truediv__(self, other: "Dim") -> "Dim":
        return Dim(tuple(a - b for a, b in zip(self.exponents, other.exponents)))

    def __pow__(self, k) -> "Dim":
        k = Fraction(k)
        return Dim(tuple(a * k for a in self.exponents))

    @property
    def dimensionless(self) -> bool:
        return not any(self.exponents)

    def __str__(self) -> str:
        if self.dimensionless:
            return "1"
        parts = []
        for name, exponent in zip(BASE, self.exponents):
            if exponent == 1:
                parts.append(name)
            elif exponent:
                parts.append(f"{name}^{exponent}" if exponent.denominator == 1 else f"{name}^({exponent})")
        return "*".join(parts)


DIMENSIONLESS = Dim()


def _dim(m=0, kg=0, s=0, A=0, K=0, mol=0, cd=0) -> Dim:
    return Dim(tuple(Fraction(x) for x in (m, kg, s, A, K, mol, cd)))


UNITS: dict[str, Dim] = {
    "m": _dim(m=1),
    "kg": _dim(kg=1),
    "s": _dim(s=1),
    "A": _dim(A=1),
    "K": _dim(K=1),
    "mol": _dim(mol=1),
    "cd": _dim(cd=1),
    "N": _dim(kg=1, m=1, s=-2),
    "Pa": _dim(kg=1, m=-1, s=-2),
    "J": _dim(kg=1, m=2, s=-2),
    "W": _dim(kg=1, m=2, s=-3),
    "C": _dim(A=1, s=1),
    "V": _dim(kg=1, m=2, s=-3, A=-1),
    "F": _dim(kg=-1, m=-2, s=4, A=2),
    "Ohm": _dim(kg=1, m=2, s=-3, A=-2),
    "S": _dim(kg=-1, m=-2, s=3, A=2),
    "Wb": _dim(kg=1, m=2, s=-2, A=-1),
    "T": _dim(kg=1, s=-2, A=-1),
    "H": _dim(kg=1, m=2, s=-2, A=-2),
    "Hz": _dim(s=-1),
    "rad": DIMENSIONLESS,
    "sr": DIMENSIONLESS,
}

_PREFIXES = {
    "Y": "1e24", "Z": "1e21", "E": "1e18", "P": "1e15", "T": "1e12", "G": "1e9", "M": "1e6",
    "k": "1e3", "h": "1e2", "da": "1e1", "d": "1e-1", "c": "1e-2", "m": "1e-3", "u": "1e-6",
    "n": "1e-9", "p": "1e-12", "f": "1e-15", "a": "1e-18",
}

# Units people write out of habit, with what to write instead and the factor to SI.
_FOREIGN = {
    "bar": ("Pa", "1 bar = 1e5 Pa"),
    "mbar": ("Pa", "1 mbar = 100 Pa"),
    "psi": ("Pa", "1 psi = 6894.757 Pa"),
    "atm": ("Pa", "1 atm = 101325 Pa"),
    "g": ("kg", "1 g = 1e-3 kg"),
    "l": ("m^3", "1 l = 1e-3 m^3"),
    "L": ("m^3", "1 L = 1e-3 m^3"),
    "min": ("s", "1 min = 60 s"),
    "h": ("s", "1 h = 3600 s"),
    "deg": ("rad", "1 deg = pi/180 rad"),
    "degC": ("K", "a temperature difference of 1 degC is 1 K"),
    "rpm": ("rad/s", "1 rpm = 2*pi/60 rad/s"),
    "ohm": ("Ohm", "the unit is spelled `Ohm`"),
    "Nm": ("N*m", "products of units are written with `*`"),
    "Ws": ("J", "1 W*s = 1 J"),
}


def looks_like_unit(name: str) -> bool:
    """A unit name, accepted or not (`m`, `bar`, `mm`): to tell a unit written as a size."""
    return name in UNITS or name in _FOREIGN or any(
        name.startswith(p) and name[len(p):] in UNITS for p in _PREFIXES)


def _unknown_unit_message(name: str) -> str:
    if name in _FOREIGN:
        write, why = _FOREIGN[name]
        return (
            f"unit `{name}` is not accepted: values are SI and a unit never rescales a number; "
            f"write `{write}` and give the value in SI ({why})"
        )
    for prefix in sorted(_PREFIXES, key=len, reverse=True):
        rest = name[len(prefix):]
        if name.startswith(prefix) and rest in UNITS and rest != "kg":
            return (
                f"prefixed unit `{name}` is not accepted: values are SI and a unit never rescales "
                f"a number; write `{rest}` and give the value in {rest} "
                f"(1 {name} = {_PREFIXES[prefix]} {rest})"
            )
    known = " ".join(UNITS)
    return f"unknown unit `{name}`; units are the SI units {known}, and `1`"


def dimension_of(unit: ast.Unit, reporter: Reporter) -> Dim | None:
    """The dimension of a written unit, or None (with an error reported) if it is not valid."""
    ok = True

    def walk(node) -> Dim:
        nonlocal ok
        if isinstance(node, ast.UnitName):
            if node.name in UNITS:
                return UNITS[node.name]
            reporter.error(_unknown_unit_message(node.name), node.span)
            ok = False
            return DIMENSIONLESS
        if isinstance(node, ast.UnitNumber):
            if node.text not in ("1", "1.0"):
                reporter.error(
                    f"`{node.text}` is not a unit; the only number allowed as a unit is `1` "
                    "(dimensionless), and a unit never scales a value",
                    node.span,
                )
                ok = False
            return DIMENSIONLESS
        if isinstance(node, ast.UnitPower):
            return walk(node.base) ** node.exponent
        left, right = walk(node.left), walk(node.right)
        return left * right if node.op == "*" else left / right

    dim = walk(unit.expr)
    return dim if ok else None


_UNIT_TOKEN = re.compile(r"\s*(?:(?P<name>[A-Za-z]+)|(?P<number>\d+(?:\.\d*)?)|(?P<op>[*/^()-]))")


def dimension_of_text(text: str) -> Dim | None:
    """The dimension of a unit as written (`m^3/s`, `N*m`, `kg*m^(2)`, `1`), None where it is
    not one of the language's."""
    tokens = []
    position = 0
    while position < len(text):
        match = _UNIT_TOKEN.match(text, position)
        if match is None:
            return None
        tokens.append(match.group("name") or match.group("number") or match.group("op"))
        position = match.end()
        if position < len(text) and text[position:].strip() == "":
            break
    at = [0]

    def peek():
        return tokens[at[0]] if at[0] < len(tokens) else None

    def take():
        at[0] += 1
        return tokens[at[0] - 1]

    def exponent() -> Fraction:
        sign = -1 if peek() == "-" and take() else 1
        if peek() == "(":
            take()
            value = exponent()
            if peek() == "/":
                take()
                value = value / exponent()
            take()  # ")"
            return sign * value
        return sign * Fraction(take())

    def factor() -> Dim:
        token = take()
        if token == "(":
            inner = product()
            take()
            dim = inner
        elif token in UNITS:
            dim = UNITS[token]
        elif token in ("1", "1.0"):
            dim = DIMENSIONLESS
        else:
            raise ValueError(token)
        if peek() == "^":
            take()
            dim = dim ** exponent()
        return dim

    def product() -> Dim:
        dim = factor()
        while peek() in ("*", "/"):
            dim = dim * factor() if take() == "*" else dim / factor()
        return dim

    try:
        dim = product()
    except (ValueError, IndexError, ZeroDivisionError):
        return None
    return dim if at[0] == len(tokens) else None


def describe(dim: Dim) -> str:
    """A dimension in the user's words: a unit name where one fits, else base units."""
    if dim.dimensionless:
        return "1 (dimensionless)"
    for name, known in UNITS.items():
        if known == dim and not known.dimensionless:
            return name
    return str(dim)


class _Wild:
    """A bare number: dimensionless as a factor, of any dimension as a term (`x + 1`)."""


WILD = _Wild()

_SAME_AS_ARGUMENT = {"abs", "min", "max", "pre", "integer", "noEvent"}
_DIMENSIONLESS_ARGUMENT = {"sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                           "exp", "log", "log10"}


class DimensionChecker:
    """Infers the dimension of expressions and warns where known dimensions disagree.

    `unit_of(path)` gives the dimension of a name, or None where it has no unit; None means
    "unknown" throughout, and an unknown part silences the check of whatever contains it.
    `structural(cond)` says whether an `if` condition is decided when compiling (constants
    alone): its branches are alternative equations, whose dimensions need not agree.
    """

    def __init__(self, unit_of, reporter: Reporter, structural=lambda cond: False):
        self.unit_of = unit_of
        self.reporter = reporter
        self.structural = structural

    def equation(self, eq: ast.Equation) -> None:
        left, right = self.infer(eq.lhs), self.infer(eq.rhs)
        if isinstance(left, Dim) and isinstance(right, Dim) and left != right:
            self.reporter.warning(
                "the two sides of this equation have different dimensions: "
                f"`{describe(left)}` on the left, `{describe(right)}` on the right",
                eq.span,
            )

    def _mismatch(self, what: str, a: Dim, b: Dim, span) -> None:
        self.reporter.warning(f"{what} `{describe(a)}` and `{describe(b)}`", span)

    def infer(self, e):
        if isinstance(e, ast.Number):
            return WILD
        if isinstance(e, ast.Path):
            return self.unit_of(e)
        if isinstance(e, ast.Time):
            return UNITS["s"]
        if isinstance(e, ast.Der):
            inner = self.infer(e.arg)
            return inner / UNITS["s"] if isinstance(inner, Dim) else None
        if isinstance(e, ast.Unary):
            inner = self.infer(e.operand)
            return inner if e.op == "-" else None
        if isinstance(e, ast.IfExpr):
            self.infer(e.cond)
            a, b = self.infer(e.then), self.infer(e.else_)
            if self.structural(e.cond):
                return a if a == b else None
            if isinstance(a, Dim) and isinstance(b, Dim) and a != b:
                self._mismatch("the branches of this `if` have different dimensions:", a, b, e.span)
                return None
            return b if a is WILD else a
        if isinstance(e, ast.Call):
            return self._call(e)
        if isinstance(e, ast.Reduction):
            body = self.infer(e.body)
            return body if e.op != "prod" else (WILD if body is WILD else None)
        if isinstance(e, (ast.ArrayLit, ast.StringLit, ast.Bool, ast.CondList)):
            return None
        return self._binary(e)

    def _binary(self, e: ast.Binary):
        a, b = self.infer(e.left), self.infer(e.right)
        if e.op in ("+", "-", "==", "!=", "<", "<=", ">", ">="):
            if isinstance(a, Dim) and isinstance(b, Dim) and a != b:
                verb = "cannot add" if e.op == "+" else "cannot subtract" if e.op == "-" else "cannot compare"
                self._mismatch(f"{verb} quantities of dimensions", a, b, e.span)
                return None
            if e.op not in ("+", "-") or a is None or b is None:
                return None
            return b if a is WILD else a
        if e.op in ("and", "or"):
            return None
        if e.op == "^":
            if a is None:
                return None
            exponent = _literal(e.right)
            if a is WILD:
                return WILD
            if a.dimensionless:
                return a
            if exponent is None:
                return None
            return a ** Fraction(exponent).limit_denominator(1000)
        if a is None or b is None:
            return None
        if a is WILD and b is WILD:
            return WILD
        a = DIMENSIONLESS if a is WILD else a
        b = DIMENSIONLESS if b is WILD else b
        return a * b if e.op == "*" else a / b

    def _call(self, e: ast.Call):
        args = [self.infer(a) for a in e.args]
        known = [a for a in args if isinstance(a, Dim)]
        if e.func == "sqrt" and args:
            return args[0] ** Fraction(1, 2) if isinstance(args[0], Dim) else args[0]
        if e.func in _SAME_AS_ARGUMENT:
            if any(a is None for a in args):
                return None
            if any(k != known[0] for k in known):
                self._mismatch(f"the arguments of `{e.func}` have different dimensions:",
                               known[0], next(k for k in known if k != known[0]), e.span)
                return None
            return known[0] if known else WILD
        if e.func in _DIMENSIONLESS_ARGUMENT:
            if known and not known[0].dimensionless:
                self.reporter.warning(
                    f"the argument of `{e.func}` should be dimensionless, "
                    f"not `{describe(known[0])}`",
                    e.args[0].span,
                )
            return DIMENSIONLESS
        if e.func in ("sign", "atan2", "step", "ramp", "trapezoid", "sine", "pulse", "sawtooth"):
            return DIMENSIONLESS
        return None


def _literal(e) -> float | None:
    if isinstance(e, ast.Number):
        return e.value
    if isinstance(e, ast.Unary) and e.op == "-" and isinstance(e.operand, ast.Number):
        return -e.operand.value
    return None


# the display units (`--display NAME=UNIT`): unit -> (the SI unit it measures, its size in it,
# its zero in it): the value shown is (SI value - zero) / size
DISPLAY_UNITS = {
    "mm": ("m", 1e-3, 0.0), "um": ("m", 1e-6, 0.0), "km": ("m", 1e3, 0.0),
    "ms": ("s", 1e-3, 0.0), "min": ("s", 60.0, 0.0), "h": ("s", 3600.0, 0.0),
    "g": ("kg", 1e-3, 0.0), "bar": ("Pa", 1e5, 0.0), "kPa": ("Pa", 1e3, 0.0),
    "MPa": ("Pa", 1e6, 0.0), "degC": ("K", 1.0, 273.15), "rpm": ("rad/s", math.pi / 30, 0.0),
    "l/min": ("m^3/s", 1e-3 / 60, 0.0), "kW": ("W", 1e3, 0.0), "kN": ("N", 1e3, 0.0),
    "deg": ("rad", math.pi / 180, 0.0),
}
