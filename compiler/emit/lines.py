"""Lines of generated code and the places they came from.

Every line the emitter writes that a spec's statement caused carries that statement's place:
as a comment a person reads (`# nozzle_flapper.spec:31`) and as a tuple the runtime's errors
quote. Names of files stand inside comments and docstrings of the generated Python and C, so
they are escaped here, once.
"""

from __future__ import annotations

import os


def comment_text(text: str) -> str:
    """A name (a file's, a folder's) as it may stand inside a docstring or a comment of the
    generated Python or C: control characters, backslashes and quotes escaped, and no `*/`,
    so that no name can end the comment or the string it stands in."""
    return repr(str(text))[1:-1].replace('"', "\\x22").replace("*/", "*\\x2f")


def place_of(span) -> str:
    """A span as the generated code quotes it: `(file, line, column)`, or `None`."""
    return repr((span.file, span.line, span.column)) if span else "None"


def comment_of(span) -> str:
    """A span as the comment at the end of a generated line: `# file.spec:31`."""
    return f"# {comment_text(os.path.basename(span.file))}:{span.line}" if span else ""


class Lines:
    """Lines of code at one indentation; a line's comment starts at column 62 where the
    code leaves room."""

    def __init__(self, indent: int):
        self.lines: list[str] = []
        self.indent = indent

    def line(self, code: str, comment: str = "") -> None:
        pad = "    " * self.indent
        if comment:
            width = max(1, 60 - len(pad) - len(code))
            self.lines.append(f"{pad}{code}{' ' * width}  {comment}")
        else:
            self.lines.append(f"{pad}{code}")

    def text(self) -> str:
        return "\n".join(self.lines)
