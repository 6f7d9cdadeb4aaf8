"""What each `polesynth` command does, from parsed arguments to printed output and exit status."""

from __future__ import annotations

import errno
import json
import math
import os
import sys

from ..compiler.build import compile_model
from ..compiler.diagnostics import Diagnostic, Span, SpecError, did_you_mean, error, render
from ..compiler.front.resolve import ComponentType, Program, load_program
from ..compiler import compiling
from ..diagram.draw import scheme_panel
from ..inputs import RUN_SETTINGS, check_display, check_sets, check_settings, parse_inputs
from ..runtime.engine.plots import plot, surface_reason, surfaces
from ..runtime.engine.results import publish, temporary_beside
from ..runtime.errors import ModelError
from ..runtime.experiments import studies
from ..runtime.simulation import compute as evaluate_goal
from ..runtime.simulation import start_values
from ..runtime.simulation import run as simulate
from .progress import Progress
from .progress import StudyProgress


def report_warnings(warnings, strict: bool) -> None:
    """Print warnings; with --strict they are errors, and stop the command."""
    if strict and warnings:
        raise SpecError([Diagnostic("error", w.message, w.span, w.notes) for w in warnings])
    for w in warnings:
        print(render(w), file=sys.stderr)


def front_end(args) -> tuple[Program, ComponentType]:
    with compiling():
        program, reporter = load_program(args.file, args.lib)
    report_warnings(reporter.warnings(), args.strict)
    return program, program.component(args.component)


def model_error(exc: ModelError) -> SpecError:
    """A failed run, as a diagnostic at its place in the spec."""
    return SpecError(Diagnostic("error", exc.describe(), Span.at(exc.place)))


# ---- compute and run ---------------------------------------------------------------------------


_BOOLEANS = {"true": True, "false": False}


def parse_sets(items) -> dict[str, float]:
    values = {}
    for item in items:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise error(f"--set `{item}`: write it as NAME=VALUE")
        try:  # true and false for a Boolean; a whole number without a point is an Integer
            value = _BOOLEANS[text.strip()] if text.strip() in _BOOLEANS else \
                int(text) if text.strip().lstrip("+-").isdigit() else float(text)
        except ValueError:
            raise error(f"--set {name}: `{text}` is not a number") from None
        if math.isnan(value) or math.isinf(value):
            raise error(f"--set {name}: the value must be a finite number, not `{text}`")
        values[name] = value
    return values


def compute(args) -> int:
    compiled = compile_model(args.file, args.component, "compute", args.goal, lib=args.lib)
    report_warnings(compiled.warnings, args.strict)
    model = compiled.module
    values = parse_sets(args.set)
    check_sets(model, values, model.GOAL_INPUTS)
    try:
        start = None
        if model.START_FROM_DYNAMICS:
            dynamics = compile_model(args.file, args.component, "run", lib=args.lib).module
            start = start_values(dynamics, {n: v for n, v in values.items()
                                            if n in dynamics.SETTABLE})
        results = evaluate_goal(model, values, start)
    except ModelError as exc:
        raise model_error(exc) from None
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for name, value in results.items():
            unit = model.UNITS.get(name)
            print(f"{name} = {format(value + 0.0, '.12g')}" + (f" [{unit}]" if unit else ""))
    return 0


def run(args) -> int:
    for flag, path in (("--plot", args.plot), ("--plot3d", args.plot3d)):
        if path and not path.endswith((".png", ".svg")):
            raise error(f"{flag} {path}: the plot file ends in .png or .svg")
    folder = _results_folder(args.out)
    _check_study_flags(args, folder)
    record = [n.strip() for n in args.record.split(",") if n.strip()] if args.record else None
    if args.record is not None and not record:
        raise error("--record: name at least one variable (a,b)")
    settings = {name: getattr(args, name) for name in RUN_SETTINGS
                if getattr(args, name) is not None}
    drives = parse_inputs(args.input)
    compiled = compile_model(args.file, args.component, "run", record=record,
                             needs_simulate="stop" not in settings, drives=drives, lib=args.lib,
                             unroll=args.unroll)
    report_warnings(compiled.warnings, args.strict)
    model = compiled.module
    values = parse_sets(args.set)
    check_sets(model, values)
    check_settings(model, settings, lambda name: f"--{name} {_shown(getattr(args, name))}")
    panels = _plot_variables(args, model)
    scheme = _plot_scheme(args)
    display = check_display(model, args.display)
    if args.display_csv and not display:
        raise error("--display-csv writes the displayed variables in their display units: give "
                    "--display NAME=UNIT too")
    if folder or args.workers or args.scheduler:
        if display:
            raise error("--display: a study in chunks reports its summary in SI; run the "
                        "family here (without --out DIR, --workers or --scheduler) to see it "
                        "in display units")
        return _study(args, model, values, folder, settings)
    try:
        with Progress(model.COMPONENT) as progress:
            results = simulate(model, values, progress, args.backend, settings)
        results.display = display
        if args.plot3d and surface_reason(results):
            raise error(f"--plot3d {args.plot3d}: {surface_reason(results)}")
        _write_outputs(args, results, panels, scheme)
    except ModelError as exc:
        raise model_error(exc) from None
    if results.fallback is not None:
        print(f"polesynth: note: on the Python backend: {results.fallback}", file=sys.stderr)
    print(results.report())
    for path in (args.out, args.plot, args.plot3d):
        if path:
            print(f"wrote {path}")
    return 0


def _shown(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _results_folder(out: str | None) -> str | None:
    """What --out names: a file (.csv, .npz, in any case), else a study's results folder (an
    existing folder, a name ending in `/`, a name without an extension); else an error."""
    if out is None:
        return None
    extension = os.path.splitext(out)[1].lower()
    if extension in (".csv", ".npz"):
        return None
    if os.path.isdir(out) or out.endswith("/") or not extension:
        return out
    raise error(f"--out {out}: `{extension}` is not a results file; write `.csv` or `.npz` for "
                "a file, or a folder name (ending in `/`, or without an extension) for a "
                "study's results folder")


def _plot_variables(args, model) -> list[str] | None:
    """--plot-vars: recorded names, checked before the run."""
    if args.plot_vars is None:
        return None
    if not args.plot:
        raise error("--plot-vars chooses the panels of a plot: give --plot FILE too")
    names = [n.strip() for n in args.plot_vars.split(",") if n.strip()]
    if not names:
        raise error("--plot-vars: name at least one recorded variable (a,b)")
    for name in names:
        if name not in model.RECORD:
            raise error(f"--plot-vars {name}: `{name}` is not recorded by this run"
                        + did_you_mean(name, model.RECORD)
                        + " (the `record` of the `simulate` block chooses what is)")
    return names


def _plot_scheme(args):
    """--plot-scheme: the first panel of the plot, the model's scheme (api/diagram)."""
    if not args.plot_scheme:
        return None
    if not args.plot:
        raise error("--plot-scheme draws the scheme above the plot's panels: give --plot FILE "
                    "too")
    return scheme_panel(args.file, args.component, args.lib)


def _write_outputs(args, results, panels=None, scheme=None) -> None:
    """The results (--out) and the plot (--plot), both or neither: each is written into a
    temporary file beside its place and moved there once both are written, so that a run
    whose plot cannot be written leaves no results file that looks like its output."""
    outputs = (("--out", args.out, lambda p: results.write(p, args.display_csv)),
               ("--plot", args.plot, lambda p: plot(results, p, panels, scheme)),
               ("--plot3d", args.plot3d, lambda p: surfaces(results, p)))
    wanted = [(flag, path, write) for flag, path, write in outputs if path]
    written: list[tuple[str, str]] = []
    try:
        for flag, path, write in wanted:
            try:
                if os.path.isdir(path):
                    raise IsADirectoryError(errno.EISDIR, "it is a folder")
                try:
                    tmp = temporary_beside(path)
                except FileExistsError:
                    directory = os.path.dirname(os.path.abspath(path))
                    raise NotADirectoryError(errno.ENOTDIR, f"`{directory}` is no folder") \
                        from None
                written.append((tmp, path))
                write(tmp)
            except OSError as exc:
                raise error(f"{flag} {path}: cannot write it: {exc.strerror or exc}") from None
        for tmp, path in written:
            publish(tmp, path)
        written.clear()
    finally:
        for tmp, _ in written:
            if os.path.exists(tmp):
                os.remove(tmp)


def _check_study_flags(args, folder) -> None:
    if args.workers is not None and args.workers < 1:
        raise error(f"--workers {args.workers}: at least 1")
    if args.workers and args.scheduler:
        raise error("--workers and --scheduler exclude each other: a local cluster, or the "
                    "cluster of a scheduler")
    if args.chunk is not None and args.chunk < 1:
        raise error(f"--chunk {args.chunk}: at least 1 member a chunk")
    if (args.resume or args.trajectories) and folder is None:
        flag = "--resume" if args.resume else "--trajectories"
        raise error(f"{flag} needs a results folder: --out DIR (a name without .csv or .npz)")
    if folder and args.plot3d:
        raise error("--plot3d draws every trajectory, and a results folder keeps a summary: "
                    "write the study to a .npz or .csv file to plot it")
    if folder and args.plot:
        raise error("--plot draws every trajectory, and a results folder keeps a summary: "
                    "write the study to a .npz or .csv file to plot it")


def _study(args, model, values, folder, settings) -> int:
    """A sweep or Monte-Carlo study in chunks: on Dask workers, or here; into a results
    folder, or gathered as one run's results."""
    try:
        with StudyProgress(model.COMPONENT) as progress:
            study = studies.run_study(model, values, args.chunk or studies.CHUNK, args.workers,
                                      args.scheduler, folder, args.resume, args.trajectories,
                                      args.backend, progress, args.file, settings)
        if study.results is not None:
            _write_outputs(args, study.results, scheme=_plot_scheme(args))
    except ModelError as exc:
        raise model_error(exc) from None
    if study.fallback is not None:
        print(f"polesynth: note: on the Python backend: {study.fallback}", file=sys.stderr)
    if study.results is not None:
        print(study.results.report())
    else:
        print(studies.report(study, model.COMPONENT,
                             studies.read_method(model, values, settings), model.UNITS))
    for path in (args.out, args.plot):
        if path:
            print(f"wrote {path}" + ("/summary.npz" if path == folder else ""))
    return 0
