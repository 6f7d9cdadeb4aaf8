"""Diagnostics: spans, the one exception users see, and their rendering.

An error or a warning points at a place in a spec (`Span`) and renders as clang and rustc do:

    specs/x.spec:3:5: error: unknown component type `Resistr`; did you mean `Resistor`?
        Resistr r1;
        ^~~~~~~
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Iterable


@dataclass(frozen=True)
class Span:
    file: str
    line: int
    column: int
    end_line: int = 0
    end_column: int = 0

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"

    @classmethod
    def at(cls, place) -> "Span | None":
        """The span of a place as a generated module writes it, (file, line, column)."""
        return cls(place[0], place[1], place[2]) if place else None


@dataclass(frozen=True)
class Diagnostic:
    severity: str  # "error" or "warning"
    message: str
    span: Span | None = None
    notes: tuple[tuple[str, Span | None], ...] = ()


class SpecError(Exception):
    """The one exception that reaches a user: one or more diagnostics, at least one an error."""

    def __init__(self, diagnostics: Diagnostic | Iterable[Diagnostic]):
        if isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = tuple(diagnostics)
        super().__init__("; ".join(d.message for d in self.diagnostics))


def error(message: str, span: Span | None = None, notes=()) -> SpecError:
    return SpecError(Diagnostic("error", message, span, tuple(notes)))


@dataclass
class Reporter:
    """Collects the diagnostics of a pass so that several problems are reported in one run."""

    diagnostics: list[Diagnostic] = field(default_factory=list)

    def error(self, message: str, span: Span | None = None, notes=()) -> None:
        self.diagnostics.append(Diagnostic("error", message, span, tuple(notes)))

    def warning(self, message: str, span: Span | None = None, notes=()) -> None:
        self.diagnostics.append(Diagnostic("warning", message, span, tuple(notes)))

    def extend(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics.extend(diagnostics)

    @property
    def has_errors(self) -> bool:
        return any(d.severity == "error" for d in self.diagnostics)

    def raise_if_errors(self) -> None:
        if self.has_errors:
            raise SpecError(sorted(self.diagnostics, key=_place))

    def warnings(self) -> list[Diagnostic]:
        return sorted((d for d in self.diagnostics if d.severity == "warning"), key=_place)


def _place(d: Diagnostic):
    return (d.span.file, d.span.line, d.span.column) if d.span else ("", 0, 0)


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """`; did you mean `x`?` when a candidate is close to `name`, else the empty string."""
    # never the name itself: it is unknown here because its declaration was refused
    close = difflib.get_close_matches(name, sorted(set(candidates) - {name}), n=1, cutoff=0.6)
    return f"; did you mean `{close[0]}`?" if close else ""


class SourceCache:
    """The text of every file read, for rendering source lines under messages."""

    def __init__(self):
        self._lines: dict[str, list[str]] = {}

    def add(self, file: str, text: str) -> None:
        self._lines[file] = text.splitlines()

    def line(self, file: str, line: int) -> str | None:
        lines = self._lines.get(file)
        if lines is None:
            try:
                with open(file, encoding="utf-8", errors="replace") as f:
                    lines = f.read().splitlines()
            except OSError:
                lines = []
            self._lines[file] = lines
        if 1 <= line <= len(lines):
            return lines[line - 1]
        return None


SOURCES = SourceCache()


def source_text(span: Span, sources: SourceCache = SOURCES) -> str | None:
    """The text a one-line span covers, as written."""
    line = sources.line(span.file, span.line)
    if line is None or span.end_line != span.line or span.end_column <= span.column:
        return None
    return line[span.column - 1: span.end_column - 1]


def render(diagnostic: Diagnostic, sources: SourceCache = SOURCES) -> str:
    out = [_render_one(diagnostic.severity, diagnostic.message, diagnostic.span, sources)]
    for message, span in diagnostic.notes:
        out.append(_render_one("note", message, span, sources))
    return "\n".join(out)


def _render_one(severity: str, message: str, span: Span | None, sources: SourceCache) -> str:
    if span is None:
        return f"polesynth: {severity}: {message}"
    head = f"{span.file}:{span.line}:{span.column}: {severity}: {message}"
    text = sources.line(span.file, span.line)
    if text is None:
        return head
    text = text.replace("\r", "")
    # Keep tabs in the indentation so that the caret lines up in any terminal.
    prefix = "".join(c if c == "\t" else " " for c in text[: span.column - 1])
    width = 1
    if span.end_line == span.line and span.end_column > span.column:
        width = span.end_column - span.column
    width = max(1, min(width, len(text) - span.column + 1))
    return f"{head}\n{text}\n{prefix}^{'~' * (width - 1)}"
