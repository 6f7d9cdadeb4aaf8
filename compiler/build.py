"""From a spec file to a loaded, runnable model module, with a cache of generated modules.

The cache key is the main file, the component, the problem and the library path; an entry is
valid while every spec file it was built from has the same contents, each package it imports by
name is found in the same file, and the compiler has the same version. An entry
is the module's source, its compiled code (for this Python) and what it was built from, each
part sealed with the key and checked before it is used (runtime/cache.py).
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import marshal
import os
import sys
import types
from dataclasses import dataclass

from ..runtime import cache, model_api
from . import __version__, compiling
from .diagnostics import Diagnostic, Span, error
from .front import library
from .front.resolve import load_program

_FINGERPRINT: list[str] = []


def compiler_fingerprint() -> str:
    """The version and a hash of the compiler's own sources, in every folder of it: a changed
    compiler never reuses a module that an older one generated."""
    if not _FINGERPRINT:
        digest = hashlib.sha256(__version__.encode())
        here = os.path.dirname(os.path.abspath(__file__))
        for folder, subfolders, names in os.walk(here):
            subfolders.sort()  # the same order on every machine
            for name in sorted(names):
                if name.endswith((".py", ".j2", ".lark")):
                    path = os.path.join(folder, name)
                    with open(path, "rb") as f:
                        digest.update(os.path.relpath(path, here).encode() + f.read())
        _FINGERPRINT.append(digest.hexdigest()[:16])
    return _FINGERPRINT[0]


def _key(file: str, component: str | None, problem: str, directories: tuple[str, ...]) -> str:
    text = json.dumps([compiler_fingerprint(), os.path.abspath(file), component, problem,
                       [os.path.abspath(d) for d in directories]])
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def compile_source(source: str, filename: str) -> list[types.CodeType]:
    with compiling():
        return model_api.compile_source(source, filename)


@dataclass
class Compiled:
    module: types.ModuleType
    warnings: list[Diagnostic]
    from_cache: bool


def compile_model(file: str, component: str | None, mode: str, goal: str | None = None,
                  record: list[str] | None = None, needs_simulate: bool = True,
                  lib=(), drives: dict[str, str] | None = None,
                  unroll: bool = False) -> Compiled:
    """The model module of `file` for `mode` ("run": the dynamics; "compute": the goal given,
    or the component's only goal), from the cache when none of its specs has changed;
    `record` replaces the `simulate` block's list; `needs_simulate=False` where the settings
    come from elsewhere (a run's `--stop`); `lib`, the library directories searched first;
    `drives` (name -> "FILE.csv[:COLUMN]"), the variables `--input` drives from tables;
    `unroll`: every array equation element by element."""
    if record is not None or drives or unroll:  # in the key, as the bench's inputs are
        goal = json.dumps({"record": None if record is None else list(record),
                           "drives": {n: _table_of(n, t) for n, t in (drives or {}).items()},
                           **({"unroll": True} if unroll else {})})
    lib = tuple(str(d) for d in lib or ())
    directories = library.search_path(lib)
    directory = cache.usable_directory()
    key = _key(file, component, f"{mode}:{goal}", directories)
    cached = _from_cache(directory, key, directories) if directory else None
    if cached is not None:
        return cached
    source, warnings, built = _source_of(file, component, mode, goal, needs_simulate, lib)
    path = os.path.join(directory or cache.cache_directory(), f"{key}.py")
    code = compile_source(source, path)
    module = model_api.load(code, f"polesynth_model_{key}", path, source)
    if directory:
        _store(directory, key, source, code, built, warnings)
    return Compiled(module, warnings, False)


def _table_of(name: str, text: str) -> tuple[str, str]:
    """(the file, its column) of `--input NAME=FILE.csv[:COLUMN]`: the column NAME where none is
    given, the path absolute (the key and the module do not depend on the working folder)."""
    file, _, column = text.rpartition(":")
    if not file or not column or column.lower().endswith(".csv"):
        file, column = text, name
    return os.path.abspath(file), column


def compile_bench(file: str, component: str | None, inputs: list[str],
                  outputs: list[str] | None, lib=()) -> Compiled:
    """The test bench's module of the analyses, from the cache as compile_model's."""
    return compile_model(file, component, "bench", json.dumps([list(inputs), outputs]), lib=lib)


@dataclass(frozen=True)
class _Sources:
    """What a module was built from: every spec file read, and the file each package imported
    by name was found in."""
    files: list[str]
    packages: dict[str, str]


def _source_of(file: str, component: str | None, mode: str, goal: str | None,
               needs_simulate: bool = True, lib=()):
    """(generated source, warnings, the _Sources it was built from). The compiler's own data
    is freed when this returns: CPython compiles a large module at half the speed while millions
    of other objects are alive."""
    # deferred: a model from the cache needs none of the passes, and sympy alone takes 0.3 s
    from . import pipeline

    with compiling():
        program, reporter = load_program(file, lib)
        ctype = program.component(component)
        if mode == "run" and ctype.simulate is None and needs_simulate:
            raise error(f"component `{ctype.name}` has no `simulate` block, so there is nothing "
                        "to run; add one (`simulate { stop = ...; }`)"
                        + (" or solve a goal with `polesynth compute`" if ctype.goals else ""),
                        ctype.decl.span)
        if mode == "bench":  # goal: [inputs, outputs or None], as JSON
            inputs, outputs = json.loads(goal)
            source, plan, _ = pipeline.generate_bench(program, ctype, inputs, outputs)
        else:
            problem = pipeline.choose_problem(program, ctype, goal) if mode == "compute" \
                else pipeline.DYNAMICS
            given = json.loads(goal) if mode == "run" and goal else {}
            source, plan, _ = pipeline.generate(program, ctype, problem, given.get("record"),
                                                given.get("drives"), not given.get("unroll"))
    loaded = program.files
    tables = [file for file, _ in (json.loads(goal).get("drives", {}).values()
                                   if mode == "run" and goal else ())]
    return source, reporter.warnings() + plan.warnings, _Sources(list(loaded.files) + tables,
                                                                 dict(loaded.packages))


def _from_cache(directory: str, key: str, library_path: tuple[str, ...]) -> Compiled | None:
    """The entry of `key` if every part of it is intact and was built from the spec files as
    they are now (each package found on `library_path` where it was) by this compiler; else
    None (and it is built again)."""
    try:
        meta = json.loads(cache.read_entry(directory, f"{key}.json", key) or b"")
    except ValueError:
        return None
    if not isinstance(meta, dict) or meta.get("version") != compiler_fingerprint():
        return None
    for path, digest in meta.get("files", {}).items():
        if cache.file_digest(path) != digest:
            return None
    for name, path in meta.get("packages", {}).items():  # a new file may hide the one used
        found = library.find(name, library_path)
        if found is None or os.path.abspath(found) != path:
            return None
    source_path = os.path.join(directory, f"{key}.py")
    source = cache.read_entry(directory, f"{key}.py", key)
    if source is None or hashlib.sha256(source).hexdigest() != meta.get("source"):
        return None
    source = source.decode()
    code = _cached_code(directory, key, meta, source, source_path)
    warnings = [
        Diagnostic("warning", w["message"],
                   Span(w["file"], w["line"], w["column"], w["end_line"], w["end_column"])
                   if w.get("file") else None)
        for w in meta.get("warnings", [])
    ]
    try:
        module = model_api.load(code, f"polesynth_model_{key}", source_path, source)
    except Exception:
        return None
    return Compiled(module, warnings, True)


def _cached_code(directory: str, key: str, meta: dict, source: str, source_path: str
                 ) -> list[types.CodeType]:
    """The module's compiled code as stored beside its source (marshal, valid for this Python
    only, read only once its digest has been checked); else the source compiled again (a large
    model's source takes seconds)."""
    data = cache.read_entry(directory, f"{key}.code", key)
    if data is not None and data.startswith(importlib.util.MAGIC_NUMBER) \
            and hashlib.sha256(data).hexdigest() == meta.get("code"):
        try:
            return marshal.loads(data[len(importlib.util.MAGIC_NUMBER):])
        except (ValueError, EOFError, TypeError):
            pass
    return compile_source(source, source_path)


def _store(directory: str, key: str, source: str, code: list[types.CodeType], built: _Sources,
           warnings) -> None:
    compiled = importlib.util.MAGIC_NUMBER + marshal.dumps(code)
    meta = {
        "version": compiler_fingerprint(),
        "files": {os.path.abspath(p): cache.file_digest(p) for p in built.files},
        "packages": {name: os.path.abspath(p) for name, p in built.packages.items()},
        "source": hashlib.sha256(source.encode()).hexdigest(),
        "code": hashlib.sha256(compiled).hexdigest(),
        "warnings": [
            {"message": w.message, **({"file": w.span.file, "line": w.span.line,
                                       "column": w.span.column, "end_line": w.span.end_line,
                                       "end_column": w.span.end_column} if w.span else {})}
            for w in warnings
        ],
    }
    try:
        # the metadata last: an entry counts only once its source and code are in place
        for name, data in ((f"{key}.py", source.encode()), (f"{key}.code", compiled),
                           (f"{key}.json", json.dumps(meta, indent=1).encode())):
            cache.write_entry(directory, name, key, data)
    except OSError as exc:  # a full disk, a read-only home: run without the cache
        print(f"polesynth: note: cannot write the cache in {directory}: {exc.strerror}",
              file=sys.stderr)
