"""The built-in functions, sources and constants of the language, with their arities, and the
language's other fixed vocabularies (methods, settings)."""

from __future__ import annotations

from ...runtime import vocabulary

# name -> (least, most) number of arguments; None for no upper bound (runtime/vocabulary.py
# has each function's spelling on every backend)
FUNCTIONS: dict[str, tuple[int, int | None]] = {
    name: (b.least, b.most) for name, b in vocabulary.FUNCTIONS.items() if b.language}

SOURCES: dict[str, tuple[int, int]] = dict(vocabulary.SOURCES)

# Functions of arrays and files: interp(x, xs, ys), table(t, "file.csv", "column")
TABLES: dict[str, tuple[int, int]] = dict(vocabulary.TABLES)

REDUCTIONS = ("sum", "prod", "min", "max")

# the functions of events (language v3): pre(y), edge(b), change(v) of a discrete variable,
# initial() true at the start
EVENT_FUNCTIONS: dict[str, tuple[int, int]] = {"pre": (1, 1), "edge": (1, 1), "change": (1, 1),
                                               "initial": (0, 0)}

CONSTANTS: dict[str, float] = {name: value for name, (value, _, _) in vocabulary.CONSTANTS.items()}

SWEEP_KINDS: dict[str, int] = {"linspace": 3, "normal": 3, "uniform": 3}

METHODS = ("euler", "rk4", "rk45", "bdf", "radau", "lsoda")
FIXED_STEP_METHODS = ("euler", "rk4")
INIT_MODES = ("rest", "steady")
BACKENDS = ("native", "python")
SETTINGS = ("start", "stop", "method", "step", "rtol", "atol", "output", "record", "init", "seed",
            "eventtol", "maxevents", "events", "backend")


def arity(name: str) -> tuple[int, int | None] | None:
    return FUNCTIONS.get(name) or SOURCES.get(name) or TABLES.get(name) \
        or EVENT_FUNCTIONS.get(name)


def arity_text(least: int, most: int | None) -> str:
    if most == least:
        return f"{least} argument" + ("" if least == 1 else "s")
    if most is None:
        return f"at least {least} arguments"
    return f"{least} to {most} arguments"
