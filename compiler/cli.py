"""The `polesynth` command line."""

from __future__ import annotations

import argparse
import os
import sys

from . import __version__
from .diagnostics import SpecError, render


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="polesynth",
        description="Compile declarative .spec models, synthesize their computation plans, "
        "and run them.",
    )
    parser.add_argument("--version", action="version", version=f"polesynth {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name: str, help: str) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help, description=help)
        sub.add_argument("file", metavar="FILE.spec")
        sub.add_argument("--component", metavar="C", help="the component to work on "
                         "(default: the last one of FILE)")
        sub.add_argument("--strict", action="store_true", help="treat warnings as errors")
        return sub

    command("check", "parse and check a spec without planning it")

    plan = command("plan", "show the synthesized computation plan")
    plan.add_argument("--goal", metavar="G", help='a goal, written as in the spec: "a, b -> c"')
    plan.add_argument("--format", choices=("text", "json", "dot"), default="text")
    plan.add_argument("--explain", metavar="VAR", help="the chain of steps that computes VAR")
    plan.add_argument("--why-not", metavar="VAR", help="what stops VAR from being computed")

    comp = command("compile", "generate the Python module of a component")
    comp.add_argument("-o", dest="output", metavar="model.py", help="where to write it "
                      "(default: standard output)")

    compute = command("compute", "solve a goal on the numbers and print its outputs")
    compute.add_argument("--goal", metavar="G")
    compute.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    compute.add_argument("--json", action="store_true", help="print the outputs as JSON")

    run = command("run", "simulate a component as its simulate block says")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    run.add_argument("--out", metavar="FILE", help="write results as CSV (.csv) or NumPy (.npz)")
    run.add_argument("--plot", metavar="FILE", help="write a plot as PNG (.png) or SVG (.svg)")
    run.add_argument("--backend", choices=("native", "python"),
                     help="native (compiled, the default where it applies) or python; "
                          "overrides the simulate block's `backend`")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))
    from . import commands

    try:
        return getattr(commands, args.command)(args)
    except SpecError as exc:
        for d in exc.diagnostics:
            print(render(d), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("polesynth: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `polesynth plan ... | head`: the reader has what it wanted
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that Python's final flush cannot fail again
        return 0
    except Exception as exc:  # a bug of ours: say so plainly, without a traceback
        print(f"polesynth: internal error: {type(exc).__name__}: {exc}\n"
              "This is a bug in polesynth; please report it with the spec that caused it.",
              file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
