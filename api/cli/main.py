"""The `polesynth` command line."""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading

from ..compiler import __version__
from ..compiler.diagnostics import Diagnostic, Span, SpecError, render
from ..runtime.errors import ModelError, clear_interrupt, interrupted, note_interrupt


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
        library_flag(sub)
        return sub

    def library_flag(sub: argparse.ArgumentParser) -> None:
        sub.add_argument("--lib", action="append", default=[], metavar="DIR",
                         help="a library directory, searched for `import NAME;` before "
                         "POLESYNTH_PATH and the standard library (repeatable, in order)")

    command("check", "parse and check a spec without planning it")

    plan = command("plan", "show the synthesized computation plan")
    plan.add_argument("--goal", metavar="G", help='a goal, written as in the spec: "a, b -> c"')
    plan.add_argument("--format", choices=("text", "json", "dot"), default="text")
    plan.add_argument("--explain", metavar="VAR", help="the chain of steps that computes VAR")
    plan.add_argument("--why-not", metavar="VAR", help="what stops VAR from being computed")
    plan.add_argument("--unroll", action="store_true", help="every array equation element by "
                      "element (large regular `for` loops are otherwise kept whole)")

    comp = command("compile", "generate the Python module of a component")
    comp.add_argument("-o", dest="output", metavar="model.py", help="where to write it "
                      "(default: standard output)")

    compute = command("compute", "solve a goal on the numbers and print its outputs")
    compute.add_argument("--goal", metavar="G")
    compute.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    compute.add_argument("--json", action="store_true", help="print the outputs as JSON")

    run = command("run", "simulate a component as its simulate block says")
    run.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    run.add_argument("--out", metavar="FILE", help="write results as CSV (.csv) or NumPy (.npz); "
                     "a folder (ending in /, or without an extension) is a study's results "
                     "folder, written chunk by chunk")
    run.add_argument("--plot", metavar="FILE", help="write a plot as PNG (.png) or SVG (.svg)")
    run.add_argument("--plot-vars", metavar="A,B", help="the plot's panels: these recorded "
                     "variables, in this order (default: every recorded variable)")
    run.add_argument("--plot-scheme", action="store_true", help="with --plot: the model's "
                     "scheme (as `polesynth diagram` draws it) as the plot's first panel")
    run.add_argument("--input", action="append", default=[], metavar="NAME=FILE.csv[:COLUMN]",
                     help="drive NAME from a time table (linear between rows; the column "
                          "defaults to NAME); repeatable")
    run.add_argument("--plot3d", metavar="FILE", help="for a family of one swept parameter: a "
                     "3-D panel per recorded variable over time and the parameter (.png or .svg)")
    run.add_argument("--display", action="append", default=[], metavar="NAME=UNIT",
                     help="show NAME in a display unit in the summary and the plot (mm um km "
                          "ms min h g bar kPa MPa degC rpm l/min kW kN deg)")
    run.add_argument("--display-csv", action="store_true", help="the CSV too in the display "
                     "units (header `sv.z [mm]`); NPZ stays SI")
    run.add_argument("--backend", choices=("native", "python"),
                     help="native (compiled, the default where it applies) or python; "
                          "overrides the simulate block's `backend`")
    run.add_argument("--unroll", action="store_true", help="every array equation element by "
                     "element (large regular `for` loops are otherwise kept whole)")
    settings = run.add_argument_group("settings (each overrides the simulate block's)")
    for name, kind, what in (("start", float, "the start time [s]"),
                             ("stop", float, "the stop time [s] (then no simulate block is "
                                             "needed)"),
                             ("output", float, "the output interval [s]"),
                             ("method", str, "the integration method: lsoda, bdf, radau, "
                                             "rk45, rk4, euler"),
                             ("step", float, "the fixed step, or the largest step [s]"),
                             ("rtol", float, "the relative tolerance"),
                             ("atol", float, "the absolute tolerance"),
                             ("eventtol", float, "how closely events are located [s]"),
                             ("maxevents", int, "the most events a run may have")):
        settings.add_argument(f"--{name}", type=kind, metavar=kind.__name__.upper(), help=what)
    settings.add_argument("--record", metavar="A,B", help="the recorded variables (indexed "
                          "names, der(x) and whole arrays as in `record`), replacing the "
                          "simulate block's list")
    study = run.add_argument_group("studies (sweeps and Monte Carlo in chunks, docs/studies.md)")
    study.add_argument("--workers", type=int, metavar="N", help="run the chunks on a local "
                       "Dask cluster of N processes")
    study.add_argument("--scheduler", metavar="ADDRESS", help="run the chunks on the Dask "
                       "cluster of this scheduler (tcp://host:8786)")
    study.add_argument("--chunk", type=int, metavar="N", help="members a chunk (default 250)")
    study.add_argument("--resume", action="store_true", help="continue the interrupted study "
                       "of the --out folder, without running its finished chunks again")
    study.add_argument("--trajectories", action="store_true", help="keep every member's "
                       "trajectories in the --out folder, not only the summary")

    at = dict(action="append", default=[], metavar="NAME=VALUE",
              help="the operating point: a parameter's or an input's value")
    lin = command("linearize", "the linear model (A, B, C, D) around an operating point")
    lin.add_argument("--input", action="append", metavar="VAR", help="an input: a variable "
                     "the component leaves undetermined, or one a source equation gives "
                     "(set aside); default: the undetermined ones")
    lin.add_argument("--output", action="append", metavar="VAR", help="an output (default: the "
                     "recorded variables, else the component's own)")
    lin.add_argument("--at", **at)
    lin.add_argument("--steady", action="store_true", help="at the steady state (the default)")
    lin.add_argument("--time", metavar="T", help="at time T of a run of the model as written")
    lin.add_argument("--format", choices=("text", "json"), default="text")
    lin.add_argument("--out", metavar="FILE.npz", help="write A, B, C, D and the names as NumPy")

    freq = command("freqresp", "the frequency response of an output to an input (Bode)")
    freq.add_argument("--input", required=True, metavar="U")
    freq.add_argument("--output", required=True, metavar="Y")
    freq.add_argument("--from", dest="low", metavar="F", help="the lowest frequency [Hz]")
    freq.add_argument("--to", dest="high", metavar="F", help="the highest frequency [Hz]")
    freq.add_argument("--points", type=int, metavar="N", help="frequencies, log-spaced "
                      "(default 200; 30 by simulation)")
    freq.add_argument("--amplitude", metavar="A", help="by simulation with a sine of this "
                      "amplitude (default: from the linear model)")
    freq.add_argument("--at", **at)
    freq.add_argument("--time", metavar="T", help="around the state at time T of a run of the "
                      "model as written (default: its steady state)")
    freq.add_argument("--plot", metavar="FILE", help="write the Bode plot (.png or .svg)")
    freq.add_argument("--out", metavar="FILE.csv", help="write frequency,magnitude_db,phase_deg")

    st = command("steady", "the steady states over a range of a parameter or an input")
    st.add_argument("--sweep", required=True, metavar="NAME=linspace(a, b, n)")
    st.add_argument("--record", action="append", default=[], metavar="VAR",
                    help="what to report (default: the recorded variables)")
    st.add_argument("--at", **at)
    st.add_argument("--plot", nargs="?", const="steady.png", metavar="FILE",
                    help="write the characteristic (.png or .svg; default steady.png)")
    st.add_argument("--out", metavar="FILE.csv", help="write the table as CSV")

    fit = command("fit", "fit parameters to measured data by least squares")
    fit.add_argument("--data", required=True, metavar="measured.csv",
                     help="CSV with a `time` column and columns named as the recorded ones")
    fit.add_argument("--param", action="append", required=True,
                     metavar="NAME[=start[:lo:hi]]")
    fit.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    fit.add_argument("--plot", metavar="FILE", help="write data and fit (.png or .svg)")
    fit.add_argument("--backend", choices=("native", "python"))
    fit.add_argument("--starts", type=int, default=1, metavar="N", help="start from N points "
                     "(the given one, then points spread within the bounds) and keep the best")

    fmu = command("export", "export the component as an FMU (FMI 2.0 or 3.0) for other tools")
    fmu.add_argument("--fmi", required=True, choices=("2.0", "3.0"), help="the FMI version")
    fmu.add_argument("--source-only", action="store_true", help="the C sources without the "
                     "binary (else an export that cannot build the binary fails)")
    fmu.add_argument("--kind", choices=("me", "cs", "both"), default="both",
                     help="Model Exchange, Co-Simulation or both (the default)")
    fmu.add_argument("-o", dest="output", required=True, metavar="model.fmu")

    draw = command("diagram", "draw the component's scheme: its instances, poles and "
                   "connections, laid out automatically (docs/diagrams.md)")
    draw.add_argument("-o", dest="output", metavar="scheme.svg", help="where to write it, .svg "
                      "or .png (default: COMPONENT.svg in the current folder; - for the SVG on "
                      "standard output)")
    draw.add_argument("--depth", type=int, default=1, metavar="N", help="levels of instances "
                      "drawn: 1 the component's own (the default), 2 their insides too, ...")
    draw.add_argument("--expand", action="append", default=[], metavar="INSTANCE",
                      help="draw this instance's inside within its box (`nf`, `sv.nf`); "
                      "repeatable")
    draw.add_argument("--plan", action="store_true", help="draw the plan over the scheme: the "
                      "steps of each box, the loop blocks and their tears")
    draw.add_argument("--goal", metavar="G", help="with --plan: the plan of this goal")

    lib = commands.add_parser("lib", help="list the library path and the packages on it",
                              description="list the library path and the packages on it")
    library_flag(lib)

    fmt = commands.add_parser("format", help="lay a spec out canonically (to standard output)",
                              description="lay a spec out canonically (to standard output)")
    fmt.add_argument("file", metavar="FILE.spec")
    fmt.add_argument("--check", action="store_true", help="change nothing; exit 1 and name "
                     "the file if formatting would change it")
    fmt.add_argument("--in-place", action="store_true", help="rewrite the file")
    lsp = commands.add_parser("lsp", help="the language server, for editors (stdio)",
                              description="the language server, for editors (stdio); needs "
                              "pip install 'polesynth[lsp]'")
    library_flag(lsp)
    return parser


ANALYSES = ("linearize", "freqresp", "steady", "fit", "export")
PLANNING = ("check", "plan", "compile")
LIBRARY = ("lib",)
DRAWING = ("diagram",)
EDITING = ("format", "lsp")


def _on_interrupt(signum, frame):
    note_interrupt()
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))
    clear_interrupt()
    watching = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, _on_interrupt) if watching else None
    try:
        return _command(args)
    finally:
        if watching:
            signal.signal(signal.SIGINT, previous)


def _commands_of(command: str):
    """The module of a command, imported when it runs: `polesynth --help` and a run from the
    cache do not import the compiler's passes, an analysis's scipy or the FMU exporter."""
    name = "analyses" if command in ANALYSES else "planning" if command in PLANNING \
        else "library" if command in LIBRARY else "editing" if command in EDITING \
        else "drawing" if command in DRAWING else "commands"
    return importlib.import_module(f".{name}", __package__)


def _command(args) -> int:
    try:
        return getattr(_commands_of(args.command), args.command)(args)
    except KeyboardInterrupt:
        print("polesynth: interrupted", file=sys.stderr)
        return 130
    except SpecError as exc:
        if interrupted():  # a run stopped by Ctrl-C inside compiled code, not the model's
            print("polesynth: interrupted", file=sys.stderr)
            return 130
        for d in exc.diagnostics:
            print(render(d), file=sys.stderr)
        return 1
    except ModelError as exc:  # the model's own error, where no command placed it
        print(render(Diagnostic("error", exc.describe(), Span.at(exc.place))), file=sys.stderr)
        return 1
    except BrokenPipeError:  # `polesynth plan ... | head`: the reader has what it wanted
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # so that Python's final flush cannot fail again
        return 0
    except Exception as exc:  # a bug of ours: say so plainly, without a traceback
        if interrupted():  # Ctrl-C inside compiled code, come back as its error
            print("polesynth: interrupted", file=sys.stderr)
            return 130
        print(f"polesynth: internal error: {type(exc).__name__}: {exc}\n"
              "This is a bug in polesynth; please report it with the spec that caused it.",
              file=sys.stderr)
        return 1
