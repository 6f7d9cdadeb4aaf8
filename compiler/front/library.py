"""The library path: where `import a.b;` finds the package `a.b`, and which packages are on it.

The path is, in order: the directories given with `--lib` (the API's `lib=`), those of the
environment variable POLESYNTH_PATH (separated by the system's path separator), then the standard
library installed with polesynth (the folder `library` of the package `polesynth`: api/library
in a checkout). The first directory that holds the file `a/b.spec` gives the package; that file
must declare `package a.b;`, which the loader checks at the import.
"""

from __future__ import annotations

import importlib.util
import os
import re

ENVIRONMENT = "POLESYNTH_PATH"

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")  # the grammar's NAME


def standard_library() -> str:
    """The directory of the standard library, installed with polesynth's own modules."""
    spec = importlib.util.find_spec("polesynth")  # imported already: the compiler is inside it
    return os.path.join(list(spec.submodule_search_locations)[0], "library")


def search_path(lib=(), environ=os.environ) -> tuple[str, ...]:
    """The library directories in search order: `lib`, then POLESYNTH_PATH's (empty entries
    left out), then the standard library."""
    given = tuple(str(directory) for directory in lib or ())
    listed = tuple(d for d in environ.get(ENVIRONMENT, "").split(os.pathsep) if d)
    return given + listed + (standard_library(),)


def package_file(name: str) -> str:
    """The file of the package `a.b` inside a library directory: `a/b.spec`."""
    return os.path.join(*name.split(".")) + ".spec"


def find(name: str, path) -> str | None:
    """The file of the package `name` in the first directory of `path` that holds one."""
    relative = package_file(name)
    for directory in path:
        candidate = os.path.join(directory, relative)
        if os.path.isfile(candidate):
            return candidate
    return None


def packages(path) -> list[tuple[str, str]]:
    """(name, file) of each package on `path`, by name: each `a/b.spec` under a library
    directory that declares `package a.b;`, the file from the first directory that holds one
    (the file an import finds: one that declares another package hides the name, as it does
    from an import; a package's other files, such as hydraulics/oil.spec, are no packages)."""
    first: dict[str, str] = {}
    for directory in path:
        for name, file in _spec_files(directory):
            first.setdefault(name, file)
    return sorted((name, file) for name, file in first.items() if declared_package(file) == name)


def declared_package(file: str) -> str:
    """The package that the first statement of `file` declares, "" if none (or unreadable):
    read by the lexer alone, up to the first `;`."""
    # deferred: the parser's tables are built when first imported, and only a listing of the
    # library needs them here (an import reads its file through the loader's parse)
    from .parser import tokens

    try:
        with open(file, encoding="utf-8") as f:
            text = f.read().removeprefix("\ufeff")
    except (OSError, UnicodeDecodeError):
        return ""
    words = []
    for token in tokens(text):
        if token.type == "SEMICOLON":
            break
        words.append(token)
    kinds = [t.type for t in words]
    if kinds[:1] != ["PACKAGE"] or len(kinds) % 2 or kinds[1::2] != ["NAME"] * (len(kinds) // 2) \
            or any(k != "DOT" for k in kinds[2::2]):
        return ""
    return "".join(str(t) for t in words[1:])


def _spec_files(directory: str):
    """(package name, file) of each `.spec` file under `directory` whose path is a dotted name
    (`fluid/pipes.spec`: `fluid.pipes`), in a fixed order; hidden folders left out."""
    for folder, subfolders, names in os.walk(directory):
        subfolders[:] = sorted(d for d in subfolders if _NAME.fullmatch(d))
        relative = os.path.relpath(folder, directory)
        parts = [] if relative == os.curdir else relative.split(os.sep)
        for name in sorted(names):
            stem, extension = os.path.splitext(name)
            if extension == ".spec" and _NAME.fullmatch(stem):
                yield ".".join(parts + [stem]), os.path.join(folder, name)
