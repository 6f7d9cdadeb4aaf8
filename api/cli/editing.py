"""The commands for editing specs: `format` (the canonical layout) and `lsp` (the language
server, which needs the extra `polesynth[lsp]`)."""

from __future__ import annotations

import importlib.util
import os
import sys

from ..compiler.diagnostics import error
from ..compiler.front.format import format_text
from ..compiler.front.parser import read_and_parse


def format(args) -> int:
    if os.path.isdir(args.file):
        raise error(f"cannot format `{args.file}`: it is a directory")
    text, _ = read_and_parse(args.file)  # refuses what does not parse, with its error
    formatted = format_text(text, args.file)
    if args.check:
        if formatted != text:
            print(f"{args.file}: would be reformatted", file=sys.stderr)
            return 1
        return 0
    if args.in_place:
        if formatted != text:
            with open(args.file, "w", encoding="utf-8") as f:
                f.write(formatted)
            print(f"reformatted {args.file}", file=sys.stderr)
        return 0
    sys.stdout.write(formatted)
    return 0


def lsp(args) -> int:
    if importlib.util.find_spec("pygls") is None or importlib.util.find_spec("lsprotocol") is None:
        print("polesynth: the language server needs pygls and lsprotocol: "
              "pip install 'polesynth[lsp]'", file=sys.stderr)
        return 2
    # deferred: pygls is an optional extra, imported only by this command
    from ..lsp.server import serve

    serve(args.lib)
    return 0
