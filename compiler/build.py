"""From a spec file to a loaded, runnable model module, with a cache of generated modules.

The cache key is the main file, the component and the problem; an entry is valid while every
spec file it was built from has the same contents and the compiler has the same version.
"""

from __future__ import annotations

import contextlib
import gc
import hashlib
import json
import os
import sys
import types
from dataclasses import dataclass

from . import __version__
from .diagnostics import Diagnostic, Span, error
from .goals import DYNAMICS, Problem, goal_problem, parse_goal
from .resolve import ComponentType, Program, load_program

# The symbolic passes (sympy) are imported where they are used: a run from the cache needs none
# of them, and importing sympy alone takes longer than loading a cached model.


@contextlib.contextmanager
def compiling():
    """The compiler allocates millions of objects and frees few cycles: the cycle collector's
    repeated scans of them made planning grow faster than the system. It runs again after."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def plan_problem(system, problem: Problem):
    from .emit import record_list
    from .planner import plan_dynamics, plan_goal

    if problem.is_goal:
        return plan_goal(system, problem.inputs, problem.outputs, problem.text, problem.span)
    return plan_dynamics(system, record_list(system, system.root.simulate))


def generate(program: Program, ctype: ComponentType, problem: Problem):
    """(source of the module, plan, system)."""
    from .emit import emit_module, record_list
    from .flatten import flatten

    system = flatten(program, ctype)
    plan = plan_problem(system, problem)
    record = record_list(system, ctype.simulate) if not problem.is_goal else []
    source = emit_module(system, plan, record, ctype.simulate,
                         problem.outputs if problem.is_goal else None)
    return source, plan, system


def cache_directory() -> str:
    root = os.environ.get("POLESYNTH_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "polesynth")
    return root


def _digest(path: str) -> str | None:
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError:
        return None


_FINGERPRINT: list[str] = []


def compiler_fingerprint() -> str:
    """The version and a hash of the compiler's own sources: a changed compiler never reuses a
    module that an older one generated."""
    if not _FINGERPRINT:
        digest = hashlib.sha256(__version__.encode())
        here = os.path.dirname(os.path.abspath(__file__))
        for folder in (here, os.path.join(here, "templates")):
            for name in sorted(os.listdir(folder)):
                if name.endswith((".py", ".j2", ".lark")):
                    with open(os.path.join(folder, name), "rb") as f:
                        digest.update(name.encode() + f.read())
        _FINGERPRINT.append(digest.hexdigest()[:16])
    return _FINGERPRINT[0]


def _key(file: str, component: str | None, problem: str) -> str:
    text = json.dumps([compiler_fingerprint(), os.path.abspath(file), component, problem])
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def load_source(source: str, name: str, filename: str) -> types.ModuleType:
    module = types.ModuleType(name)
    module.__file__ = filename
    exec(compile(source, filename, "exec"), module.__dict__)
    return module


@dataclass
class Compiled:
    module: types.ModuleType
    warnings: list[Diagnostic]
    from_cache: bool


def compile_model(file: str, component: str | None, mode: str, goal: str | None = None,
                  ) -> Compiled:
    """The model module of `file` for `mode` ("run": the dynamics; "compute": the goal given,
    or the component's only goal), from the cache when none of its specs has changed."""
    directory = cache_directory()
    key = _key(file, component, f"{mode}:{goal}")
    cached = _from_cache(directory, key)
    if cached is not None:
        return cached
    with compiling():
        program, reporter = load_program(file)
        ctype = program.component(component)
        problem = choose_problem(program, ctype, goal) if mode == "compute" else DYNAMICS
        source, plan, _ = generate(program, ctype, problem)
    warnings = reporter.warnings() + plan.warnings
    path = os.path.join(directory, f"{key}.py")
    module = load_source(source, f"polesynth_model_{key}", path)
    _store(directory, key, source, program, warnings)
    return Compiled(module, warnings, False)


def choose_problem(program: Program, ctype: ComponentType, goal: str | None) -> Problem:
    """The goal given on the command line, else the component's only `goal`."""
    if goal is not None:
        return parse_goal(program, ctype, goal)
    if len(ctype.goals) == 1:
        return goal_problem(ctype.goals[0])
    if not ctype.goals:
        raise error(f"component `{ctype.name}` has no `goal`; give one with --goal \"a, b -> c\"",
                    ctype.decl.span)
    raise error(f"component `{ctype.name}` has {len(ctype.goals)} goals; choose one with --goal",
                ctype.decl.span, notes=[("a goal", g.span) for g in ctype.goals])


def _from_cache(directory: str, key: str) -> Compiled | None:
    meta_path = os.path.join(directory, f"{key}.json")
    source_path = os.path.join(directory, f"{key}.py")
    try:
        with open(meta_path) as f:
            meta = json.load(f)
        with open(source_path) as f:
            source = f.read()
    except (OSError, ValueError):
        return None
    if meta.get("version") != compiler_fingerprint():
        return None
    for path, digest in meta.get("files", {}).items():
        if _digest(path) != digest:
            return None
    warnings = [
        Diagnostic("warning", w["message"],
                   Span(w["file"], w["line"], w["column"], w["end_line"], w["end_column"])
                   if w.get("file") else None)
        for w in meta.get("warnings", [])
    ]
    try:
        module = load_source(source, f"polesynth_model_{key}", source_path)
    except Exception:
        return None
    return Compiled(module, warnings, True)


def _store(directory: str, key: str, source: str, program: Program, warnings) -> None:
    files = {os.path.abspath(p): _digest(p) for p in program.files.files}
    meta = {
        "version": compiler_fingerprint(),
        "files": files,
        "warnings": [
            {"message": w.message, **({"file": w.span.file, "line": w.span.line,
                                       "column": w.span.column, "end_line": w.span.end_line,
                                       "end_column": w.span.end_column} if w.span else {})}
            for w in warnings
        ],
    }
    try:
        os.makedirs(directory, exist_ok=True)
        for name, text in ((f"{key}.py", source), (f"{key}.json", json.dumps(meta, indent=1))):
            tmp = os.path.join(directory, f".{name}.{os.getpid()}")
            with open(tmp, "w") as f:
                f.write(text)
            os.replace(tmp, os.path.join(directory, name))
    except OSError as exc:  # a read-only home: run without the cache
        print(f"polesynth: note: cannot write the cache in {directory}: {exc.strerror}",
              file=sys.stderr)
