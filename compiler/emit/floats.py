"""A loop block's function on the floats of a single member: numpy's calls become `math`'s.

One numpy call on a scalar costs about a microsecond, ten to forty times a plain float
operation, and Newton's iteration calls a block's function several times a step: on a single
member it runs this variant (the numpy one where floats cannot give real numbers). Code that
calls a numpy function without a float counterpart gets no such variant.
"""

from __future__ import annotations

import re

from ...runtime import vocabulary

# numpy name -> its spelling on floats (runtime/vocabulary.py)
_MATH = vocabulary.float_spellings()


def with_math(code: str) -> str | None:
    """The code with numpy's functions replaced by `math`'s and Python's own, for floats (an
    `if` becomes `b if c else d`); None where it uses something without a float counterpart."""
    out = _on_floats(code)
    out = re.sub(r"\bnp\.(\w+)\b", lambda m: _MATH.get(m.group(1), m.group(0)), out)
    return None if re.search(r"\bnp\.", out) else out


# numpy's element-wise functions of several arguments, as Python writes them on floats
_ON_FLOATS = {
    "np.where": lambda c, a, b: f"({a} if {c} else {b})",
    "np.logical_and": lambda a, b: f"({a} and {b})",
    "np.logical_or": lambda a, b: f"({a} or {b})",
    "np.logical_not": lambda a: f"(not {a})",
    "np.minimum": lambda a, b: f"min({a}, {b})",
    "np.maximum": lambda a, b: f"max({a}, {b})",
}
_ON_FLOATS_CALL = re.compile(r"\b(" + "|".join(re.escape(k) for k in _ON_FLOATS) + r")\(")


def _on_floats(code: str) -> str:
    """Each call of _ON_FLOATS in the code rewritten, its arguments first."""
    out, position = [], 0
    while True:
        match = _ON_FLOATS_CALL.search(code, position)
        if match is None:
            out.append(code[position:])
            return "".join(out)
        args, depth, start, k = [], 0, match.end(), match.end()
        while k < len(code):
            ch = code[k]
            if ch in "([{":
                depth += 1
            elif ch in ")]}":
                if depth == 0:
                    break
                depth -= 1
            elif ch == "," and depth == 0:
                args.append(code[start:k])
                start = k + 1
            k += 1
        args.append(code[start:k])
        form = _ON_FLOATS[match.group(1)]
        try:
            rewritten = form(*(_on_floats(a.strip()) for a in args))
        except TypeError:  # not the number of arguments expected: leave the call as it is
            rewritten = code[match.start():k + 1]
        out.append(code[position:match.start()] + rewritten)
        position = k + 1
