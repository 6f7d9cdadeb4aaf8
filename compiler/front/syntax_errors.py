"""Syntax errors in the user's words: lark's exceptions become the Diagnostic of a SpecError;
and the text a parse refuses before it starts (control characters).

lark says which token it did not expect and which terminals it would have taken; a user is better
served by what the mistake probably is (a unit written without its space, a keyword used as a
name, a missing `;` shown at the end of its line) and by what to write instead.
"""

from __future__ import annotations

import re

from lark import Lark, Token
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput

from ..diagnostics import Diagnostic, Span, error

KEYWORDS = frozenset(
    "import component extends param const var pole fn init goal tear assert simulate sweep der "
    "time if then else and or not".split()
)
# Reserved since version 2: a v1 spec that used one as a name is told so.
NEW_KEYWORDS = frozenset(
    "package for in connect flow discrete when reinit initial state noEvent sample terminate"
    .split()
)
# Reserved since version 3.
V3_KEYWORDS = frozenset("elsewhen Boolean Integer".split())

# how a message names a terminal that lark's grammar names
_TOKEN_WORDS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": "a string",
    "COMPARE": "a comparison",
    "MULOP": "`*` or `/`",
    "_LSUB": "`[`",
    "_LBRACK": "`[`",
    "_COLON": "`:`",
    "$END": "the end of the file",
}


# where the statements that start with a keyword stand, for a keyword found elsewhere
_STATEMENT_PLACES = {
    "reinit": "`reinit(x, value);` stands only in the body of a `when`",
    "terminate": "`terminate(\"why\");` stands only in the body of a `when`",
    "connect": "`connect(a, b);` is a statement of a component's body (or of a `for` in it), "
               "not of a `when` or `initial` block, nor part of an expression",
    "when": "`when condition { ... }` is a statement of a component's body (or of a `for` in "
            "it), not part of an expression or of another block",
    "initial": "`initial { ... }` is a block of a component's body",
    "for": "`for i in a:b { ... }` is a statement of a component's body, of `initial` or of "
           "another `for`; in an expression, a reduction reads `sum(x[i] for i in 1:n)`",
}
# a keyword right after one of these is written as a name, not as a misplaced statement
_DECLARING = {"var", "param", "const", "discrete", "pole", "fn", "component", "state", "tear",
              ","}


def syntax_error(parser: Lark, exc: UnexpectedInput, text: str, file: str) -> Diagnostic:
    """The error to show for what `parser` raised on `text`, the text of `file`."""
    if isinstance(exc, UnexpectedCharacters):
        line, column = exc.line, exc.column
        rest = text[exc.pos_in_stream :]
        span = Span(file, line, column, line, column + 1)
        if rest.startswith("/*"):
            return Diagnostic("error", "unterminated block comment; close it with `*/`", span)
        if rest.startswith('"'):
            return Diagnostic(
                "error", 'unterminated string; close it with `"` on the same line', span
            )
        char = rest[0] if rest else ""
        shown = f"`{char}`" if char.isprintable() and char.strip() else f"U+{ord(char):04X}"
        hint = ""
        if char == "'":
            hint = '; strings are written in double quotes, `"..."`'
        elif char == "#":
            hint = "; comments start with `//`"
        elif char in "\ufeff\u200b\u200c\u200d\u2060":
            hint = " (an invisible character, pasted in with the text: delete it)"
        elif not char.isascii():
            hint = "; names are ASCII letters, digits and `_`"
        return Diagnostic("error", f"unexpected character {shown}{hint}", span)

    token = getattr(exc, "token", None)
    expected = getattr(exc, "expected", None) or getattr(exc, "accepts", None) or set()
    if isinstance(exc, UnexpectedEOF) or token is None or token.type == "$END":
        lines = text.splitlines() or [""]
        line, column = len(lines), len(lines[-1]) + 1
        span = Span(file, line, column, line, column + 1)
        want = _expected_list(parser, expected)
        return Diagnostic(
            "error", "unexpected end of file" + (f"; expected {want}" if want else ""), span
        )

    span = Span(file, token.line, token.column, token.end_line, token.end_column)
    value = str(token)
    if text.startswith("/*", token.start_pos):
        return Diagnostic("error", "unterminated block comment; close it with `*/`", span)
    if value == "if" and "NUMBER" in expected:
        return Diagnostic(
            "error",
            "an `if` expression used as an operand must be in parentheses: "
            "`(if c then a else b)`",
            span,
        )
    if token.type == "PACKAGE":
        return Diagnostic("error", "`package P;` is the file's first statement, and there is "
                          "only one", span)
    previous = _token_before(parser, text, token.start_pos)
    naming = previous is not None and str(previous) in _DECLARING
    if value in _STATEMENT_PLACES and not naming:
        return Diagnostic("error", f"`{value}` cannot stand here: {_STATEMENT_PLACES[value]}",
                          span)
    if value in NEW_KEYWORDS and "NAME" in expected:
        return Diagnostic(
            "error", f"`{value}` is a reserved word since version 2 of the language and cannot "
            "be used as a name; rename it", span)
    if value in V3_KEYWORDS and "NAME" in expected:
        return Diagnostic(
            "error", f"`{value}` is a reserved word since version 3 of the language and cannot "
            "be used as a name; rename it", span)
    if value in KEYWORDS and "NAME" in expected:
        return Diagnostic(
            "error", f"`{value}` is a reserved keyword and cannot be used as a name", span
        )
    if token.type == "_LSUB":
        declared = _token_before(parser, text, previous.start_pos) if previous is not None else None
        if declared is not None and str(declared) == "discrete":
            return Diagnostic(
                "error", f"`{previous}` is a `discrete` variable: a single number, not an array; "
                "declare one for each element (`discrete a = 0, b = 0;`)", span)
        if previous is not None and previous.type == "NUMBER":
            return Diagnostic(
                "error", "a `[` right after a number opens an index; put a space before a "
                f"unit: `{previous} [...]`", span)
        return Diagnostic(
            "error", "unexpected `[`: a `[` right after a name is an index or a size; put a "
            "space before a unit (`x [m]`)", span)
    if token.type == "_LBRACK" and "NUMBER" in expected:
        return Diagnostic(
            "error", "an array literal `[...]` stands only as the value of an array parameter "
            "or as an argument of `interp`", span)
    if token.type == "_LBRACK" and previous is not None and token.start_pos > 0 \
            and text[token.start_pos - 1].isspace() \
            and (previous.type in ("NAME", "NUMBER") or str(previous) in ("]", ")")):
        return Diagnostic(
            "error", "unexpected `[` after a space: an index attaches to its name with no space "
            "(`x[i]`); a unit stands only after a declaration (`var x [m];`)", span)
    want = _expected_list(parser, expected)
    if "SEMICOLON" in expected and previous is not None and previous.end_line < token.line:
        # A missing `;` is best shown where it belongs, at the end of the previous line.
        span = Span(
            file, previous.end_line, previous.end_column, previous.end_line, previous.end_column + 1
        )
        return Diagnostic("error", f"expected `;` after `{previous}`", span)
    shown = f"keyword `{value}`" if value in KEYWORDS | NEW_KEYWORDS | V3_KEYWORDS \
        else f"`{value}`"
    message = f"unexpected {shown}" + (f"; expected {want}" if want else "")
    return Diagnostic("error", message, span)


def _expected_list(parser: Lark, expected) -> str:
    if "NUMBER" in expected and "NAME" in expected:
        return "an expression"
    words = sorted({_describe_terminal(parser, name) for name in expected})
    if len(words) == 1:
        return words[0]
    if len(words) <= 6:
        return "one of " + ", ".join(words)
    return ""


def _describe_terminal(parser: Lark, name: str) -> str:
    if name in _TOKEN_WORDS:
        return _TOKEN_WORDS[name]
    pattern = next((t.pattern for t in parser.terminals if t.name == name), None)
    if pattern is not None and pattern.type == "str":
        return f"`{pattern.value}`"
    return name.lower()


def _token_before(parser: Lark, text: str, position: int) -> Token | None:
    previous = None
    try:
        for tok in parser.lex(text[:position]):
            previous = tok
    except UnexpectedInput:
        return None
    return previous


_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]|\r(?!\n)")


def refuse_control_characters(text: str, file: str) -> None:
    """A control character (a lone carriage return, an escape) hides the text after it from a
    terminal and an editor: a spec that holds one says more than its reader sees."""
    found = _CONTROL.search(text)
    if found is None:
        return
    line = text.count("\n", 0, found.start()) + 1
    column = found.start() - (text.rfind("\n", 0, found.start()) + 1) + 1
    what = "a carriage return without a line feed" if found[0] == "\r" else "a control character"
    raise error(f"{what} (U+{ord(found[0]):04X}) in the text: it hides what follows it from "
                "terminals and editors; delete it", Span(file, line, column, line, column + 1))
