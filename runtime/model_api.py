"""The generated model module's interface: the one contract between the compiler, which writes
it (compiler/emit/model.py.j2), and everything that runs it (the Python backend, the native
backend, the FMU exporter, studies, analyses, the API).

The generated Python module is the intermediate form of polesynth: readable, runnable on its
own, and the single source every backend builds from. This module declares what it holds,
loads it from its code (checking that it holds it) and answers the questions about it that the
backends would otherwise each answer their own way.
"""

from __future__ import annotations

import linecache
import re
import types

# A module of the dynamics (a `simulate` block or an analysis's bench), its names by kind.
SIMULATION = {
    # what it is
    "COMPONENT": "the component's name",
    "TITLE": "the first line of the component's documentation",
    "SPEC": "the spec file it was generated from",
    "PROBLEM": "what was planned: `dynamics` or a goal",
    "DOCS": "name -> its documentation in the spec",
    "UNITS": "name -> its unit as written",
    # its parameters
    "SETTABLE": "the parameters a run may set (`--set`)",
    "CONSTANTS": "the constants, which no run may set",
    "DERIVED": "the parameters whose defaults follow other parameters",
    "REQUIRED": "parameters without a value: name -> (where declared, where its instance "
                "gives none)",
    "PARAMETER_NAMES": "identifier in the code -> parameter name",
    "PARAMETER_PLACES": "identifier in the code -> where the parameter is declared",
    # its variables
    "STATES": "the states, in the order of x",
    "ARRAYS": "the arrays of numbers the spec declares: name -> size",
    "DISCRETE": "the states that are `discrete` variables (by index): only events change them",
    "RECORD": "what a run records, as written",
    "NAMES": "identifier in the code -> variable name",
    "PLACES": "identifier in the code -> where it is computed (file, line, column)",
    "HOSTS": "the host modules called, (module, folder)",
    # its settings and the problem at the start
    "SETTING_PLACES": "setting -> where the `simulate` block gives it",
    "START_FREE": "the states Newton solves for at the start (by index)",
    "START_ROWS": "the start equations that determine them (by index)",
    "START_EQUATIONS": "every start equation, (as written, where)",
    "HAS_JACOBIAN": "whether evaluate(..., 'jacobian') gives d der(x)/dx",
    "KEEPS_ARRAYS": "whether evaluate() reads x a part at a time and fills arrays a box at a "
                    "time",
    # its events
    "WHENS": "the `when`s, a row a condition of each branch: (as written, where, sample "
             "index or None, actions)",
    "BRANCHES": "each WHENS row's (statement, branch, whether it may fire at the start): of "
                "one statement's rows, only the first branch that fires does",
    "DISCRETE_EQUATIONS": "the discrete equations in the order a round evaluates them: "
                          "(state index, as written, where)",
    "TYPES": "the Integer and Boolean parameters and discrete variables: name -> type",
    "CROSSINGS": "what each zero-crossing function watches: (as written, where)",
    "TIMED": "the crossings of relations of time and parameters: time events",
    "INTERP_POINTS": "(where, the points) of each `interp` whose points are parameters",
    "DELAYS": "each delay(expr, T): (as written, where); bind(p).history keeps the run's past",
    "LEFTOVERS": "equations computed by other means, checked at every sample: (as written, where)",
    # its functions
    "parameters": "parameters(given) -> every parameter's value",
    "initial_state": "initial_state(p) -> x0 as the inits say",
    "settings": "settings(p) -> the `simulate` block's settings",
    "samples": "samples(p) -> the Monte-Carlo samples",
    "sweeps": "sweeps(p) -> the swept parameters",
    "corners": "corners(p, start, stop) -> the instants where a source has a corner",
    "bind": "bind(p) -> evaluate(t, x, want) with the parameters bound in",
    "evaluate": "evaluate(env, t, x, want): the model at (t, x), `want` one of EVALUATE_MODES",
}

# what evaluate() gives, by its `want`
EVALUATE_MODES = {
    "derivatives": "der(x)",
    "record": "(der(x), the recorded values)",
    "jacobian": "d der(x)/dx, {(row, column): value} of its nonzeros (where HAS_JACOBIAN)",
    "events": "(the zero-crossing functions, the `when` conditions)",
    "actions": "the values each `when` body assigns, read before the event",
    "round": "a round of the event iteration: (the discrete equations' values, the `when` "
             "conditions after them, the values each `when` body assigns)",
    "initial": "the start instant's round: as `round`, with initial() true",
    "linear": "the outputs and d(der(x), outputs)/d(states, inputs) (a bench, where HAS_LINEAR)",
    "start": "the start equations: residuals, d/dx, scales",
    "delays": "the delayed expressions now (where DELAYS): what the history evaluates",
    "all": "every variable, a dict",
}

# A test bench of the analyses adds these to a module of the dynamics.
BENCH = {
    "INPUTS": "the bench's inputs",
    "SOURCES": "input -> its source set aside (as written, where)",
    "OUTPUTS": "the bench's outputs",
    "TIME_PLACES": "where the model depends on time, besides the bench's drives",
    "HAS_LINEAR": "whether evaluate(..., 'linear') is there",
}

# the parameters a bench adds for each input u: its operating point op(u), whether it follows
# its source set aside follow(u), the amplitude(u) and frequency(u) of a sine on it
BENCH_PARAMETERS = ("op", "follow", "amplitude", "frequency")


def bench_parameter(kind: str, name: str) -> str:
    """The name of one of the bench's parameters of input `name`: `op(sv.U)`."""
    return f"{kind}({name})"


def is_bench_parameter(name: str) -> bool:
    """One of the parameters the bench adds (`op(U)`), not the component's own."""
    return name.partition("(")[0] in BENCH_PARAMETERS and name.endswith(")")


# A module of a goal (`polesynth compute`).
GOAL = {
    "COMPONENT": SIMULATION["COMPONENT"], "TITLE": SIMULATION["TITLE"],
    "SPEC": SIMULATION["SPEC"], "PROBLEM": SIMULATION["PROBLEM"], "DOCS": SIMULATION["DOCS"],
    "UNITS": SIMULATION["UNITS"], "TYPES": SIMULATION["TYPES"],
    "SETTABLE": SIMULATION["SETTABLE"],
    "CONSTANTS": SIMULATION["CONSTANTS"], "DERIVED": SIMULATION["DERIVED"],
    "REQUIRED": SIMULATION["REQUIRED"], "PARAMETER_NAMES": SIMULATION["PARAMETER_NAMES"],
    "PARAMETER_PLACES": SIMULATION["PARAMETER_PLACES"],
    "STATES": SIMULATION["STATES"], "NAMES": SIMULATION["NAMES"],
    "PLACES": SIMULATION["PLACES"], "HOSTS": SIMULATION["HOSTS"],
    "parameters": SIMULATION["parameters"], "initial_state": SIMULATION["initial_state"],
    "GOAL_INPUTS": "the goal's inputs besides the states",
    "GOAL_OUTPUTS": "the goal's outputs",
    "START_FROM_DYNAMICS": "whether the states start as the dynamics' start problem says",
    "solve": "solve(p, t, inputs) -> the outputs",
    "bind": "bind(p) -> a function of (t, inputs)",
}

# each loop block's facts, a module-level constant BLOCK_<number> (a runtime.support.BlockInfo)
BLOCK_PREFIX = "BLOCK_"


class InterfaceError(Exception):
    """A module that does not hold what a generated model holds (a module of another version)."""


def is_goal(model) -> bool:
    return "solve" in vars(model)


def is_bench(model) -> bool:
    return "INPUTS" in vars(model)


def has_events(model) -> bool:
    """Whether a run has events to find: `when`s, zero crossings or discrete equations (the
    start instant's event iteration evaluates them)."""
    return bool(model.WHENS or model.CROSSINGS or model.DISCRETE_EQUATIONS)


def derivative_places(model) -> dict:
    """state -> where the step that computes its derivative is (file, line, column)."""
    identifiers = {name: ident for ident, name in model.NAMES.items()}
    return {s: model.PLACES.get(identifiers.get(f"der({s})")) for s in model.STATES}


def has_delays(model) -> bool:
    """Whether the model reads its past (`delay`): a run keeps its history, member by member."""
    return bool(getattr(model, "DELAYS", ()))


def calls_hosts(model) -> bool:
    """Whether a host function takes part (a Python function the spec names)."""
    return bool(model.HOSTS)


# above this many computed variables, tracing the model into a graph takes longer than the
# Python backend's whole run of a model that size
MAX_NATIVE_VARIABLES = 20_000


def native_refusal(hosts: bool, states: int, variables: int, delays: bool = False
                   ) -> str | None:
    """Why the native backend does not apply to a model (what the plan and the run say), or
    None where it does."""
    if hosts:
        return "a host function takes part (it has no expression to compile)"
    if delays:
        return ("`delay` reads the run's past, which the native backend's integrators do not "
                "keep")
    if not states:
        return "a model without states has nothing to integrate"
    if variables > MAX_NATIVE_VARIABLES:
        return f"the model is large ({variables} variables, more than {MAX_NATIVE_VARIABLES:,})"
    return None


def block_info(model, number: int):
    """The facts of loop block `number` (a runtime.support.BlockInfo), or None."""
    return vars(model).get(f"{BLOCK_PREFIX}{number}")


def code_of(model) -> list[types.CodeType]:
    """The module's compiled code, which the native backend traces once more."""
    return model.__polesynth_code__


def source_of(model) -> str:
    """The module's source: what tracebacks read, and what a study sends to its workers."""
    return model.__polesynth_source__


def check(model) -> None:
    """Raise InterfaceError unless `model` holds every name of its kind."""
    if is_goal(model):
        names = set(GOAL)
    else:
        names = set(SIMULATION) | (set(BENCH) if is_bench(model) else set())
    missing = sorted(names - set(vars(model)))
    if missing:
        raise InterfaceError(f"the module {model.__name__} is not a polesynth model of this "
                             f"version: it has no {', '.join(missing)}")


_TOP_LEVEL = re.compile(r"^(?:def |[A-Za-z_]\w* = )", re.MULTILINE)


def compile_source(source: str, filename: str) -> list[types.CodeType]:
    """The module compiled statement group by statement group, each at its own lines: CPython's
    compiler needs memory many times a source's size, and a model of 100,000 components
    compiled whole takes twice as long, most of it in fetching fresh memory."""
    starts = [m.start() for m in _TOP_LEVEL.finditer(source)] + [len(source)]
    try:
        parts, line = [], 0
        for a, b in zip([0] + starts, starts):
            text = source[a:b]
            parts.append(compile("\n" * line + text, filename, "exec"))  # at its own lines
            line += text.count("\n")
        return parts
    except SyntaxError:  # a group was cut in the middle of a statement
        return [compile(source, filename, "exec")]


def load(code: list[types.CodeType], name: str, filename: str, source: str) -> types.ModuleType:
    """The module run from its code, checked to be a model; its source is what tracebacks and
    a fault's place read (not the file, which may be gone or start with the cache's seal)."""
    module = types.ModuleType(name)
    module.__file__ = filename
    module.__polesynth_source__ = source
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
    for part in code:
        exec(part, module.__dict__)
    module.__polesynth_code__ = code
    check(module)
    return module
