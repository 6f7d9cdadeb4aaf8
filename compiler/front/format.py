"""The canonical layout of a .spec file, `polesynth format` and the language server's formatting.

It works on the tokens and the comments of the text, not by printing the AST back: every token is
written as it was (a construct the formatter knows nothing of keeps working), only the space
between tokens changes. The layout:

- 4 spaces of indent per level of a block's braces; one statement a line; a line break that the
  source has inside a statement is kept, as a continuation line one level deeper (long `var`
  lists and expressions stay as their author broke them);
- one space around `=`, `:=`, `->`, the comparisons, binary `+` and `-`, `and`, `or`; `*`, `/` and
  `^` written tight as the repository writes them (`d*w_rel`, `q^2`); a space after a comma;
  nothing inside a unit (`[m^3/s]`);
- at most one blank line between statements and between components, none after a `{` or
  before a `}`; no trailing whitespace, one newline at the end;
- comments and `///` kept where they are; the doc strings of consecutive declaration lines, and
  consecutive trailing comments, aligned in a column.

A text that does not parse is refused with its syntax error; the result is checked to parse to
the same program (format_text raises FormatError, a SpecError, where it would not: the one
known case is a `///` above a line of several declarations, which documents each of them).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, fields, is_dataclass

from ..diagnostics import Diagnostic, Span, SpecError
from .parser import parse
from .syntax_errors import KEYWORDS, NEW_KEYWORDS, V3_KEYWORDS

INDENT = 4

_TOKEN = re.compile(r"""
    (?P<block_comment>/\*[\s\S]*?\*/)
  | (?P<line_comment>//[^\n]*)
  | (?P<string>"[^"\n]*")
  | (?P<number>(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>:=|->|==|!=|<=|>=|\S)
""", re.VERBOSE)
_SPACE = re.compile(r"[ \t\r\n\f]*")

# spaced on both sides (binary `-` too, told apart from a sign by what precedes it)
_SPACED = {"=", ":=", "->", "==", "!=", "<=", ">=", "<", ">", "+", "-"}
_TIGHT = {"*", "/", "^", ":", "."}
_OPERATORS = _SPACED | _TIGHT
# keywords that a `(` follows without a space: `der(x)`, `connect(a, b)`
_CALLS = {"der", "noEvent", "sample", "initial", "connect", "reinit", "terminate"}
# after these a `-` is a sign
_BEFORE_SIGN = _OPERATORS | {"(", "[", ",", "if", "then", "else", "and", "or", "not", "in", "{"}
_DECLARATIONS = {"param", "const", "var", "discrete"}
_KEYWORDS = KEYWORDS | NEW_KEYWORDS | V3_KEYWORDS


class FormatError(SpecError):
    """The formatted text would not parse to the same program: refused, the text left as it
    is."""

    def __init__(self, file: str):
        super().__init__(Diagnostic(
            "error", f"`{file}` cannot be laid out without changing what it means: a `///` "
            "documents every declaration of the line below it, so a line of several "
            "declarations under one keeps its layout; give each declaration a line of its own "
            "(or report it, if that is not the case)"))


@dataclass
class _Token:
    kind: str  # block_comment, line_comment, string, number, name, op
    text: str
    breaks: int  # line breaks in the space before it
    adjacent: bool  # no space at all before it


@dataclass
class _Line:
    indent: int
    parts: list[str] = field(default_factory=list)
    doc_at: int | None = None  # index in parts where its last declaration doc string starts
    docs: int = 0  # doc strings on the line
    comment: str | None = None  # a trailing `//` comment
    blank_before: bool = False

    def code(self, upto: int | None = None) -> str:
        return " " * self.indent + "".join(self.parts[:upto])


def _tokens(text: str) -> list[_Token]:
    out, at = [], 0
    while True:
        space = _SPACE.match(text, at)
        at = space.end()
        if at >= len(text):
            return out
        match = _TOKEN.match(text, at)
        kind = match.lastgroup
        out.append(_Token(kind, match.group(), space.group().count("\n"), space.end() ==
                          space.start()))
        at = match.end()


def _matching_braces(tokens: list[_Token]) -> dict[int, bool]:
    """For each `{`: True where it opens a block (a body of statements, one line each, or an
    empty body), False where it stays on its line (a relation's `{module.func}`, a `when`'s
    condition list)."""
    blocks, stack = {}, []
    for k, tok in enumerate(tokens):
        if tok.text == "{" and tok.kind == "op":
            stack.append(k)
        elif tok.text == "}" and tok.kind == "op" and stack:
            start = stack.pop()
            inner = tokens[start + 1:k]
            blocks[start] = not inner or any(t.text == ";" or t.kind.endswith("comment")
                                             for t in inner)
    return blocks


def _signs(tokens: list[_Token]) -> set[int]:
    """The indices of the `-` and `+` that are signs, not binary operators."""
    signs, prev = set(), None
    for k, tok in enumerate(tokens):
        if tok.kind.endswith("comment"):
            continue
        if tok.kind == "op" and tok.text in ("-", "+") and (
                prev is None or prev.text in _BEFORE_SIGN or prev.text in (";", "}")
                or prev.kind == "name" and prev.text in _KEYWORDS and prev.text != "time"):
            signs.add(k)
        prev = tok
    return signs


class _Layout:
    """Lays the tokens out in lines, in one pass."""

    def __init__(self, tokens: list[_Token]):
        self.tokens = tokens
        self.blocks = _matching_braces(tokens)
        self.signs = _signs(tokens)
        self.lines: list[_Line] = []
        self.line: _Line | None = None
        self.closed = False  # the line is finished but for a trailing comment
        self.depth = 0
        self.nesting = 0  # open ( and [ of the statement
        self.open_blocks: list[bool] = []
        self.brackets: list[bool] = []  # per open `[`: whether it is a unit's
        self.head: str | None = None  # the first token of the statement being written
        self.prev: int | None = None  # index of the last token written

    def run(self) -> list[_Line]:
        for k, tok in enumerate(self.tokens):
            if self.closed:
                self.closed = False
                if tok.breaks == 0 and (tok.kind == "line_comment" or tok.kind ==
                                        "block_comment" and self.ends_line(k)):
                    self.line.comment = tok.text
                    self.end_line()
                    continue
                self.end_line()
            if tok.kind == "line_comment" or (tok.kind == "block_comment"
                                              and (tok.breaks or k == 0) and self.ends_line(k)):
                self.comment(tok)
            elif tok.kind == "op" and tok.text == "}" and self.open_blocks[-1:] != [False]:
                self.close_block(k)
            else:
                self.place(k, tok)
        self.end_line()
        return self.lines

    def ends_line(self, k: int) -> bool:
        return k + 1 == len(self.tokens) or self.tokens[k + 1].breaks > 0

    # ---- lines ------------------------------------------------------------------------------

    def end_line(self) -> None:
        if self.line is not None and (self.line.parts or self.line.comment is not None):
            self.lines.append(self.line)
        self.line, self.closed = None, False

    def start_line(self, tok: _Token, continuation: bool) -> None:
        blank = tok.breaks >= 2 and not continuation and bool(self.lines) \
            and not self.lines[-1].code().endswith("{")
        self.line = _Line((self.depth + continuation) * INDENT, blank_before=blank)

    def end_statement(self) -> None:
        self.closed = True
        self.head, self.nesting, self.brackets = None, 0, []

    def comment(self, tok: _Token) -> None:
        if tok.breaks == 0 and self.line is not None and self.line.parts:
            self.line.comment = tok.text
            self.end_line()
            return
        self.end_line()
        self.start_line(tok, self.head is not None)
        self.line.parts.append(tok.text)
        self.end_line()

    def close_block(self, k: int) -> None:
        if self.open_blocks:
            self.open_blocks.pop()
        self.end_line()
        self.depth = max(0, self.depth - 1)
        self.head, self.nesting, self.brackets = None, 0, []
        self.line = _Line(self.depth * INDENT)
        self.line.parts.append("}")
        self.prev = k
        after = self.tokens[k + 1] if k + 1 < len(self.tokens) else None
        if after is not None and after.text in (";", "elsewhen"):
            self.head = "}"  # the statement goes on: `} elsewhen c {`
        else:
            self.end_statement()

    # ---- tokens -----------------------------------------------------------------------------

    def place(self, k: int, tok: _Token) -> None:
        mid_statement = self.head is not None
        if self.line is None:
            self.start_line(tok, mid_statement)
        elif tok.breaks and mid_statement and self.line.parts \
                and tok.text not in ("{", "}", ";", "elsewhen"):
            self.end_line()
            self.start_line(tok, True)
        line = self.line
        if line.parts:
            line.parts.append(self.space(k))
        if self.head is None:
            self.head = tok.text
        if tok.kind == "string" and self.is_doc(k):
            line.doc_at = len(line.parts)
            line.docs += 1
        line.parts.append(tok.text)
        self.track(k, tok)
        self.prev = k

    def is_doc(self, k: int) -> bool:
        after = self.tokens[k + 1] if k + 1 < len(self.tokens) else None
        return self.head in _DECLARATIONS and self.nesting == 0 and after is not None \
            and after.text in (";", ",")

    def track(self, k: int, tok: _Token) -> None:
        if tok.kind != "op":
            return
        text = tok.text
        if text in ("(", "["):
            self.nesting += 1
            if text == "[":
                self.brackets.append(self.in_unit() or self.opens_unit(k))
        elif text in (")", "]"):
            self.nesting = max(0, self.nesting - 1)
            if text == "]" and self.brackets:
                self.brackets.pop()
        elif text == "{":
            block = self.blocks.get(k, True)
            self.open_blocks.append(block)
            if block:
                self.end_statement()
                self.depth += 1
        elif text == "}":
            if self.open_blocks:
                self.open_blocks.pop()
        elif text == ";" and self.nesting == 0:
            self.end_statement()

    def in_unit(self) -> bool:
        return bool(self.brackets) and self.brackets[-1]

    def opens_unit(self, k: int) -> bool:
        """A `[` after a name, a number or a closing bracket, with space between: a unit (a `[`
        right after a name is an index or a size)."""
        prev = self.tokens[self.prev] if self.prev is not None else None
        return not self.tokens[k].adjacent and prev is not None and (
            prev.kind in ("name", "number") or prev.text in (")", "]"))

    def space(self, k: int) -> str:
        tok, prev = self.tokens[k], self.tokens[self.prev]
        text = tok.text
        if self.in_unit():
            return ""
        if tok.kind == "block_comment" or prev.kind == "block_comment":
            return " "
        if text == "[":
            # an index or a size stays glued to its name: the lexer tells them from a unit so
            return "" if tok.adjacent and prev.kind in ("name", "number") \
                or prev.text in ("(", "[") else " "
        if text in (",", ";", ")", "]", ".") or prev.text in ("(", "[", ".") \
                or self.prev in self.signs:
            return ""
        if text in _TIGHT or prev.text in _TIGHT:
            return ""
        if text == "(":
            call = prev.kind == "name" and (prev.text in _CALLS or prev.text not in _KEYWORDS)
            return "" if call else " "
            return ""
        if text == "}" or prev.text == "{":  # an inline brace: `{module.func}`
            return ""
        return " "


def _render(lines: list[_Line]) -> str:
    codes = [line.code() for line in lines]
    def doc_head(k: int) -> int:
        return len(lines[k].code(lines[k].doc_at).rstrip())

    for run in _runs(lines, _ends_with_doc, doc_head):
        column = max(doc_head(k) for k in run) + 1
        for k in run:
            line = lines[k]
            codes[k] = line.code(line.doc_at).rstrip().ljust(column) \
                + "".join(line.parts[line.doc_at:])
    for run in _runs(lines, lambda line: line.comment is not None and bool(line.parts),
                     lambda k: len(codes[k])):
        column = max(len(codes[k]) for k in run) + 2
        for k in run:
            codes[k] = codes[k].ljust(column) + lines[k].comment
    out = []
    for line, code in zip(lines, codes):
        if line.blank_before and out:
            out.append("")
        out.append((code if line.parts else " " * line.indent + line.comment).rstrip())
    return "\n".join(out) + "\n" if out else ""


# a line whose cell would stand this much further right or left starts a column of its own
_COLUMN_REACH = 16


def _ends_with_doc(line: _Line) -> bool:
    """The line's one doc string ends it (`"doc";` or `"doc",`): aligned with its neighbours'."""
    return line.doc_at is not None and line.docs == 1 \
        and "".join(line.parts[line.doc_at + 1:]) in (",", ";")


def _runs(lines: list[_Line], has, width) -> list[list[int]]:
    """The runs of consecutive lines (no blank line between) that `has` a cell to align, of
    cells near enough to share a column."""
    runs, run, low, high = [], [], 0, 0
    for k, line in enumerate(lines):
        near = run and not line.blank_before and has(line) \
            and width(k) - low <= _COLUMN_REACH and high - width(k) <= _COLUMN_REACH
        if not near and run:
            runs.append(run)
            run = []
        if has(line):
            if not run:
                low = high = width(k)
            run.append(k)
            low, high = min(low, width(k)), max(high, width(k))
    if run:
        runs.append(run)
    return runs


def format_text(text: str, file: str = "<text>") -> str:
    """The canonical layout of `text`. Raises SpecError where it does not parse."""
    text = text.removeprefix("\ufeff")
    before = parse(text, file)
    result = _render(_Layout(_tokens(text)).run())
    if program_shape(parse(result, file)) != program_shape(before):
        raise FormatError(file)
    return result


def program_shape(node):
    """A parsed file as nested tuples without its spans: what it means, not where it is
    written."""
    if is_dataclass(node):
        return (type(node).__name__,) + tuple(
            program_shape(getattr(node, f.name)) for f in fields(node)
            if not isinstance(getattr(node, f.name), Span))
    if isinstance(node, (tuple, list)):
        return tuple(program_shape(item) for item in node)
    return node
