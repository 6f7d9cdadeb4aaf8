"""sympy expressions as Python source for generated models, on floats and numpy arrays alike."""

from __future__ import annotations

import builtins
import keyword
import re

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from ...runtime import vocabulary
from ..diagnostics import error
from ..flat.symbolic import Source

# Names the generated code uses itself; a spec name that equals one of them gets a suffix.
_RESERVED = set(keyword.kwlist) | set(dir(builtins)) | {
    "np", "rt", "p", "t", "x", "given", "system", "values", "inputs", "math", "delays",
}

_NUMPY_FUNCTIONS = vocabulary.numpy_spellings()  # sympy name -> np.<name>


class Names:
    """Python identifiers for spec names: dots become underscores, clashes get a suffix."""

    def __init__(self, names):
        self.identifier: dict[str, str] = {}
        taken: set[str] = set()
        for name in names:
            base = re.sub(r"\W", "_", name.replace("der(", "der_").replace(")", "")).strip("_")
            base = base or "v"
            ident = base
            if ident in _RESERVED or ident[0].isdigit():
                ident = ident + "_"
            n = 1
            while ident in taken:
                n += 1
                ident = f"{base}_{n}"
            taken.add(ident)
            self.identifier[name] = ident

    def __getitem__(self, name: str) -> str:
        return self.identifier[name]


class ModelPrinter(PythonCodePrinter):
    """Prints with numpy functions, so that every expression works on arrays of a batch."""

    def __init__(self, names: Names, aliases: dict[str, str] | None = None,
                 delays: dict | None = None):
        super().__init__({"fully_qualified_modules": False, "allow_unknown_functions": True})
        self.names = names
        self.aliases = aliases if aliases is not None else {}  # spec name -> the code it reads
        self.delays = delays or {}  # each delay(e, T) of the model -> its number

    def _print_delay(self, e):
        """delay(e, T) read from the run's history, which evaluates e at time - T."""
        return f"delays.at({self.delays[e]}, t - ({self._print(e.args[1])}), t, x)"

    def _print_Symbol(self, s):
        if s.name == "time":
            return "t"
        return self.aliases.get(s.name) or self.names[s.name]

    def _print_Function(self, e):
        name = type(e).__name__
        if name == "unwatched":
            return self._print_unwatched(e)
        if isinstance(e, Source):
            return f"rt.{name}({', '.join(self._print(a) for a in e.args)})"
        if name in _NUMPY_FUNCTIONS:
            return f"{_NUMPY_FUNCTIONS[name]}({', '.join(self._print(a) for a in e.args)})"
        raise error(f"cannot generate code for the function `{name}`")

    _print_sin = _print_cos = _print_tan = _print_asin = _print_acos = _print_atan = \
        _print_sinh = _print_cosh = _print_tanh = _print_asinh = _print_atanh = _print_exp = \
        _print_log = _print_Abs = _print_sign = _print_atan2 = _print_floor = _print_Function

    def _print_Pow(self, e, rational=False):
        base, exponent = e.args
        if exponent == sp.S.Half:
            return f"np.sqrt({self._print(base)})"
        if exponent == -sp.S.Half:
            return f"1/np.sqrt({self._print(base)})"
        if exponent.is_Integer and exponent < 0:
            inner = base if exponent == -1 else sp.Pow(base, -exponent, evaluate=False)
            return f"1/{self.parenthesize(inner, 100)}"
        if exponent.is_Rational and not exponent.is_Integer:
            return f"{self.parenthesize(base, 100)}**({exponent.p}/{exponent.q})"
        return super()._print_Pow(e, rational)

    def _print_Rational(self, e):
        return f"{e.p}/{e.q}"

    def _print_Float(self, e):
        return repr(float(e))

    def _print_Pi(self, e):
        return "np.pi"

    def _print_Exp1(self, e):
        return "np.e"

    def _print_Min(self, e):
        return self._fold("np.minimum", e.args)

    def _print_Max(self, e):
        return self._fold("np.maximum", e.args)

    def _fold(self, fn, args):
        out = self._print(args[0])
        for a in args[1:]:
            out = f"{fn}({out}, {self._print(a)})"
        return out

    def _print_Piecewise(self, e):
        *branches, (last, last_cond) = e.args
        out = self._print(last)
        if last_cond != sp.true:
            out = f"np.where({self._branch(last_cond)}, {out}, np.nan)"
        for value, cond in reversed(branches):
            out = f"np.where({self._branch(cond)}, {self._print(value)}, {out})"
        return out

    def _branch(self, cond):
        """A condition of an `if`, its relations through rt.mode: between events the run
        freezes them (Modelica's branches fixed while the integrator and Newton work)."""
        self._in_branch = getattr(self, "_in_branch", 0) + 1
        try:
            return self._print(cond)
        finally:
            self._in_branch -= 1

    def _print_unwatched(self, e):
        return f"({self._print(e.args[0])})"

    def _print_Relational(self, e):
        op = {"==": "==", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}[e.rel_op]
        text = f"({self._print(e.lhs)} {op} {self._print(e.rhs)})"
        if getattr(self, "_in_branch", 0) and op in ("<", "<=", ">", ">=") \
                and type(e.lhs).__name__ != "unwatched":
            return f'rt.mode("{text}", {text})'
        return text

    def _print_And(self, e):
        return self._fold("np.logical_and", e.args)

    def _print_Or(self, e):
        return self._fold("np.logical_or", e.args)

    def _print_Not(self, e):
        return f"np.logical_not({self._print(e.args[0])})"

    def _print_BooleanTrue(self, e):
        return "True"

    def _print_BooleanFalse(self, e):
        return "False"

    def _print_Derivative(self, e):
        raise error("cannot generate code for a derivative of a non-differentiable expression")

    def _print_Subs(self, e):
        raise error("cannot generate code for a derivative of a non-differentiable expression")

    def _print_NaN(self, e):
        return "np.nan"

    def _print_Infinity(self, e):
        return "np.inf"

    def _print_NegativeInfinity(self, e):
        return "-np.inf"



class PlaceholderPrinter(ModelPrinter):
    """Prints the k-th symbol of a template as `{k}`: the code of a component type's equation is
    printed once and formatted with each instance's names."""

    def __init__(self, symbols: tuple[str, ...]):
        super().__init__(None)
        self.position = {name: k for k, name in enumerate(symbols)}

    def _print_Symbol(self, s):
        if s.name == "time":
            return "t"
        return "{%d}" % self.position[s.name]
