"""What the server knows of the files: the texts of the open documents, every file parsed once
per version (the standard library lazily, on the first import that reads it, then kept), the
tokens of a text, and the conversions between the compiler's places and the protocol's.

Places: a `Span` counts lines and columns from 1, the protocol from 0; both count characters of
the line (the protocol's UTF-16 units differ only beyond the Basic Multilingual Plane, which
the language's tokens never reach).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from lsprotocol import types
from pygls.uris import from_fs_path, to_fs_path

from ..compiler.diagnostics import SOURCES, SpecError, Span
from ..compiler.front import syntax as ast
from ..compiler.front.parser import parse, read_and_parse, tokens

_WORD = re.compile(r"[A-Za-z0-9_]+|\S")


def path_of(uri: str) -> str:
    return os.path.abspath(to_fs_path(uri) or uri)


def uri_of(path: str) -> str:
    return from_fs_path(os.path.abspath(path)) or path


@dataclass(frozen=True)
class Parsed:
    stamp: object  # the open document's text, or the file's (mtime, size) on disk
    result: ast.SpecFile | SpecError


class Documents:
    """The open documents and the parses of every file read. Parsing goes through the
    compiler's one LALR parser, which is not reentrant: call `read` from one thread only (the
    server's worker)."""

    def __init__(self):
        self.texts: dict[str, str] = {}  # path -> text of the open document
        self.versions: dict[str, int] = {}
        self._parsed: dict[str, Parsed] = {}
        self._tokens: dict[str, tuple[str, list]] = {}

    def open(self, path: str, text: str, version: int) -> None:
        self.texts[path] = text.removeprefix("\ufeff")
        self.versions[path] = version

    def close(self, path: str) -> None:
        self.texts.pop(path, None)
        self.versions.pop(path, None)

    def text(self, path: str) -> str | None:
        """The text of a file as the editor has it, else as the disk has it."""
        if path in self.texts:
            return self.texts[path]
        try:
            with open(path, encoding="utf-8") as f:
                return f.read().removeprefix("\ufeff")
        except (OSError, UnicodeDecodeError):
            return None

    def read(self, path: str) -> ast.SpecFile:
        """The parsed file, as `compiler.front.loader.load` reads it; parsed again only when
        its text changed. Raises its SpecError."""
        path = os.path.abspath(path)
        stamp = self.stamp(path)
        cached = self._parsed.get(path)
        if cached is None or cached.stamp != stamp:
            cached = Parsed(stamp, self._parse(path))
            self._parsed[path] = cached
        if isinstance(cached.result, SpecError):
            raise cached.result
        return cached.result

    def stamp(self, path: str):
        """What tells one text of a file from another: the open document's text, else the
        file's modification time and size (None where it cannot be read)."""
        if path in self.texts:
            return self.texts[path]
        try:
            status = os.stat(path)
        except OSError:
            return None
        return status.st_mtime_ns, status.st_size

    def _parse(self, path: str) -> ast.SpecFile | SpecError:
        try:
            if path in self.texts:
                text = self.texts[path]
                SOURCES.add(path, text)
                return parse(text, path)
            return read_and_parse(path)[1]
        except SpecError as exc:
            return exc

    def parsed(self, path: str) -> ast.SpecFile | None:
        """The last parse of a file that succeeded, if any (no parse started here)."""
        cached = self._parsed.get(os.path.abspath(path))
        return cached.result if cached is not None and isinstance(cached.result,
                                                                   ast.SpecFile) else None

    def tokens(self, path: str) -> list:
        """The lexer's tokens of the file's text (comments left out), up to the first
        character that starts none."""
        text = self.text(path) or ""
        cached = self._tokens.get(path)
        if cached is None or cached[0] != text:
            cached = (text, list(tokens(text)))
            self._tokens[path] = cached
        return cached[1]


# ---- places -----------------------------------------------------------------------------------


def position(line: int, column: int) -> types.Position:
    return types.Position(max(0, line - 1), max(0, column - 1))


def span_range(span: Span | None, text_line: str | None = None) -> types.Range:
    """The range of a span; one without an end runs to the end of the word at its start."""
    if span is None:
        return types.Range(types.Position(0, 0), types.Position(0, 0))
    if span.end_line:
        return types.Range(position(span.line, span.column),
                           position(span.end_line, span.end_column))
    line = text_line if text_line is not None else SOURCES.line(span.file, span.line) or ""
    word = _WORD.match(line, span.column - 1)
    end = word.end() + 1 if word else span.column + 1
    return types.Range(position(span.line, span.column), position(span.line, end))


def token_range(token) -> types.Range:
    return types.Range(position(token.line, token.column),
                       position(token.end_line, token.end_column))


def location(span: Span) -> types.Location:
    return types.Location(uri_of(span.file), span_range(span))


def contains(token, line: int, column: int) -> bool:
    """Whether the cursor (1-based line and column) is on the token or right after it."""
    return token.line == line and token.column <= column <= token.end_column


def workspace_specs(folders: list[str], limit: int = 2000) -> list[str]:
    """The .spec files under the workspace folders (hidden folders and virtual environments
    left out), at most `limit`."""
    found = []
    for folder in folders:
        for directory, subfolders, names in os.walk(folder):
            subfolders[:] = sorted(d for d in subfolders if not d.startswith(".")
                                   and d not in ("node_modules", "__pycache__", "out"))
            found += [os.path.join(directory, n) for n in sorted(names) if n.endswith(".spec")]
            if len(found) >= limit:
                return found[:limit]
    return found
