"""What each `polesynth` command does, from parsed arguments to printed output and exit status."""

from __future__ import annotations

import sys

from .diagnostics import Diagnostic, SpecError, render
from .resolve import Program, ComponentType, load_program, unset_parameters


def report_warnings(warnings, strict: bool) -> None:
    """Print warnings; with --strict they are errors, and stop the command."""
    if strict and warnings:
        raise SpecError([Diagnostic("error", w.message, w.span, w.notes) for w in warnings])
    for w in warnings:
        print(render(w), file=sys.stderr)


def front_end(args) -> tuple[Program, ComponentType]:
    program, reporter = load_program(args.file)
    report_warnings(reporter.warnings(), args.strict)
    return program, program.component(args.component)


def check(args) -> int:
    program, ctype = front_end(args)
    warnings = [
        Diagnostic(
            "warning",
            f"parameter `{name}` has no default and no value; give it one "
            f"(`{name} = ...` where it is instantiated, or `--set {name}=...`) before a run",
            param.span,
        )
        for name, param in unset_parameters(program, ctype)
    ]
    report_warnings(warnings, args.strict)
    print(f"{args.file}: component `{ctype.name}` checks out")
    return 0
