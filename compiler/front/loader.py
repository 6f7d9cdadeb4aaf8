"""Read a spec file and everything it imports, each file once: a quoted path relative to its
importer, a package by its name on the library path (`library`)."""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from . import library
from . import syntax as ast
from ..diagnostics import Reporter, SpecError, error


@dataclass(frozen=True)
class LoadedFiles:
    main: str  # the display path of the file given on the command line
    files: dict[str, ast.SpecFile]  # display path -> parsed file, in load order
    imports: dict[str, tuple[str, ...]]  # display path -> display paths it imports
    library: tuple[str, ...] = ()  # the library path the packages were looked up on
    packages: dict[str, str] = field(default_factory=dict)  # package -> display path of its file

    def visible_files(self, path: str) -> list[str]:
        """The file and every file it imports, directly or not, nearest first."""
        seen, order, stack = {path}, [path], [path]
        while stack:
            for dep in self.imports.get(stack.pop(), ()):
                if dep not in seen:
                    seen.add(dep)
                    order.append(dep)
                    stack.append(dep)
        return order


def load(path: str, lib=(), read=None) -> LoadedFiles:
    """Parse `path` and its imports, packages from the library path that starts with the
    directories `lib` (library.search_path). Raises SpecError listing every file's problems.
    `read(path) -> SpecFile` reads and parses one file (default: from the disk; the language
    server's reads its open documents' texts and keeps what it parsed)."""
    from .parser import read_and_parse  # builds the LALR tables: only when a spec is read

    if read is None:
        def read(display: str) -> ast.SpecFile:
            return read_and_parse(display)[1]

    if any(ord(c) < 32 or ord(c) == 127 for c in path):
        raise error(f"cannot read {path!r}: its name holds a control character, which would "
                    "hide part of it in messages; rename the file")
    if not os.path.exists(path):
        raise error(f"cannot read `{path}`: no such file")
    if os.path.isdir(path):
        raise error(f"cannot read `{path}`: it is a directory")
    directories = library.search_path(lib)
    files: dict[str, ast.SpecFile] = {}
    imports: dict[str, tuple[str, ...]] = {}
    packages: dict[str, str] = {}
    by_real: dict[str, str] = {}
    broken: set[str] = set()  # files that did not parse: their package is unknown
    reporter = Reporter()

    def visit(display: str, stack: list[str]) -> None:
        real = os.path.realpath(display)
        by_real[real] = display
        try:
            spec = read(display)
        except SpecError as exc:
            reporter.extend(exc.diagnostics)
            files[display] = ast.SpecFile(display, (), (), ())
            imports[display] = ()
            broken.add(display)
            return
        files[display] = spec
        deps = []
        for imp in spec.imports:
            target = _package(imp, directories, reporter) if imp.package else \
                _relative(imp, display, reporter)
            if target is None:
                continue
            target_real = os.path.realpath(target)
            if target_real in stack:
                start = stack.index(target_real)
                cycle = [by_real[r] for r in stack[start:]] + [by_real[target_real]]
                reporter.error(
                    "import cycle: " + " -> ".join(f"`{c}`" for c in cycle), imp.span
                )
                continue
            if target_real in by_real:
                target = by_real[target_real]
            else:
                visit(target, stack + [target_real])
            deps.append(target)
            if imp.package:
                packages.setdefault(imp.package, target)
                if target not in broken and files[target].package != imp.package:
                    reporter.error(_declares_another(imp.package, target, files[target].package,
                                                     directories), imp.span)
        imports[display] = tuple(deps)

    visit(path, [os.path.realpath(path)])
    reporter.raise_if_errors()
    return LoadedFiles(path, files, imports, directories, packages)


def _relative(imp: ast.Import, importer: str, reporter: Reporter) -> str | None:
    """The file of `import "path";`, relative to the importing file; None (and an error) if
    there is none."""
    if "\x00" in imp.path:
        reporter.error("cannot import this path: it holds a NUL character, which no file name "
                       "can", imp.span)
        return None
    target = os.path.normpath(os.path.join(os.path.dirname(importer), imp.path))
    if os.path.isdir(target):
        reporter.error(f"cannot import `{imp.path}`: `{target}` is a folder; import the spec "
                       "files in it one by one", imp.span)
        return None
    if not os.path.isfile(target):
        reporter.error(f"cannot import `{imp.path}`: no such file `{target}`", imp.span)
        return None
    return target


def _package(imp: ast.Import, directories: tuple[str, ...], reporter: Reporter) -> str | None:
    """The file of `import a.b;` on the library path; None (and an error that lists the
    directories searched) if no directory holds one."""
    found = library.find(imp.package, directories)
    if found is None:
        searched = ", ".join(f"`{d}`" + ("" if os.path.isdir(d) else " (no such directory)")
                             for d in directories)
        reporter.error(f"cannot import `{imp.package}`: no package `{imp.package}` on the library "
                       f"path; searched for `{library.package_file(imp.package)}` in {searched}; "
                       "give the directory that holds it with `--lib DIR` or in "
                       f"{library.ENVIRONMENT}", imp.span)
    return found


def _declares_another(name: str, file: str, declared: str, directories) -> str:
    what = f"`package {declared};`" if declared else "no package (it is in the root package)"
    advice = f"; to use it, import its package: `import {declared};`" \
        if declared and library.find(declared, directories) is not None else \
        f"; declare `package {name};` as its first statement"
    return (f"cannot import `{name}`: its file `{file}` declares {what}, not `package {name};`"
            + advice)
