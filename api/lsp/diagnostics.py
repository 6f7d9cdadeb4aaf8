"""The diagnostics of a document: what `polesynth check` finds in it, and the analysis the other
features read (the resolved program, the component's system and balance, its plan on demand).

`analyse` runs the passes as `check` does (compiler/front/loader.py, resolve.py,
compiler/pipeline.py's `checked_balance` and `check_findings`), and keeps the resolved program
even where a check refused it: names can be looked up in a program that has errors elsewhere.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lsprotocol import types

import importlib

from ..compiler import compiling
from ..compiler.diagnostics import Diagnostic, Reporter, SpecError
from ..compiler.front.loader import LoadedFiles, load
from ..compiler.front.resolve import ComponentType, Program, resolve
from .documents import location, span_range, uri_of

def passes():
    """compiler/pipeline.py, imported on first use: it brings sympy (half a second), which the
    front end's findings, published first after a start, do not need."""
    return importlib.import_module("..compiler.pipeline", __package__)


SEVERITIES = {"error": types.DiagnosticSeverity.Error,
              "warning": types.DiagnosticSeverity.Warning,
              "note": types.DiagnosticSeverity.Information}


@dataclass
class Analysis:
    path: str
    text: str | None  # the text analysed
    diagnostics: list[Diagnostic]
    files: LoadedFiles | None = None
    program: Program | None = None
    root: ComponentType | None = None  # the component `check` works on
    system: object = None  # its flat system, where it checks out
    balance: object = None
    plan: object = None  # the plan of its dynamics, made on first use
    planned: bool = False
    balances: dict = field(default_factory=dict)  # qualified name -> Balance or SpecError
    complete: bool = True  # False: the front end's findings only, the balance not checked yet

    def dynamics(self):
        """(system, plan) of the root's dynamics after index reduction, the SpecError where it
        does not plan, None where it does not check; made once."""
        if not self.planned and self.system is not None:
            self.planned = True
            try:
                pipeline = passes()
                with compiling():
                    system = pipeline.reduced_system(self.program, self.root, import_hosts=False)
                    self.plan = (system, pipeline.plan_problem(system, pipeline.DYNAMICS))
            except SpecError as exc:
                self.plan = exc
        return self.plan

    def balance_of(self, ctype: ComponentType):
        """The balance of any component of the program (a SpecError where it does not check),
        computed once."""
        if ctype.name not in self.balances:
            try:
                with compiling():
                    self.balances[ctype.name] = passes().checked_balance(self.program, ctype)[1]
            except SpecError as exc:
                self.balances[ctype.name] = exc
        return self.balances[ctype.name]


def analyse(path: str, text: str | None, lib, read, front_only: bool = False) -> Analysis:
    """The analysis of the file at `path`: exactly the diagnostics `polesynth check` prints for
    it (with `--lib` `lib`), each file read by `read`. `front_only`: stop after the names and
    units (an incomplete analysis where they find no error)."""
    reporter = Reporter()
    with compiling():
        try:
            files = load(path, lib, read)
        except SpecError as exc:
            return Analysis(path, text, list(exc.diagnostics))
        program = resolve(files, reporter)
        if reporter.has_errors:
            return Analysis(path, text, list(reporter.diagnostics), files, program)
        found = reporter.warnings()
        if front_only:
            return Analysis(path, text, found, files, program, complete=False)
        pipeline = passes()
        try:
            root = program.component(None)
            system, balance = pipeline.checked_balance(program, root)
        except SpecError as exc:
            return Analysis(path, text, found + list(exc.diagnostics), files, program)
    analysis = Analysis(path, text, found + pipeline.check_findings(system, balance), files,
                        program, root, system, balance)
    analysis.balances[root.name] = balance
    return analysis


def internal_error(path: str, text: str | None, exc: Exception) -> Analysis:
    """A bug of the compiler met while checking: said at the top of the file, never a crash
    of the server."""
    return Analysis(path, text, [Diagnostic(
        "error", f"internal error of polesynth: {type(exc).__name__}: {exc}; this is a bug, "
        "please report it with the spec that caused it")])


def to_protocol(diagnostics: list[Diagnostic], main: str) -> dict[str, list[types.Diagnostic]]:
    """The protocol's diagnostics by file: each where its span is (one without a place at the
    top of `main`), its notes as related information."""
    by_file: dict[str, list[types.Diagnostic]] = {}
    for d in diagnostics:
        message = d.message
        related = []
        for note, span in d.notes:
            if span is None:
                message += f"\nnote: {note}"
            else:
                related.append(types.DiagnosticRelatedInformation(location(span), note))
        file = d.span.file if d.span is not None else main
        by_file.setdefault(file, []).append(types.Diagnostic(
            span_range(d.span), message, severity=SEVERITIES.get(d.severity),
            source="polesynth", related_information=related or None))
    return by_file


class Published:
    """What each document's check said about each file: a file's diagnostics are those of
    every open document's check, so that one document's newer check replaces only its own."""

    def __init__(self):
        self.by_document: dict[str, dict[str, list[types.Diagnostic]]] = {}

    def update(self, document: str, by_file: dict[str, list[types.Diagnostic]]):
        """(uri, diagnostics) to publish after `document`'s check said `by_file`."""
        before = self.by_document.get(document, {})
        self.by_document[document] = by_file
        others = sorted((set(before) | set(by_file)) - {document})
        return [(uri_of(f), self.of_file(f)) for f in others + [document]]

    def forget(self, document: str):
        before = self.by_document.pop(document, {})
        return [(uri_of(f), self.of_file(f)) for f in sorted(set(before) | {document})]

    def of_file(self, file: str) -> list[types.Diagnostic]:
        out, seen = [], set()
        for by_file in self.by_document.values():
            for d in by_file.get(file, ()):
                key = (d.range.start.line, d.range.start.character, d.severity, d.message)
                if key not in seen:
                    seen.add(key)
                    out.append(d)
        return out
