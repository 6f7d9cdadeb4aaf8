"""What the analysis and export commands do: `linearize`, `freqresp`, `steady`, `fit` and
`export`, from parsed arguments to printed output, files and exit status. The numbers are runtime/analysis's and
runtime/fitting's; this module chooses the bench, checks the names and formats."""

from __future__ import annotations

import csv
import json
import math
import re
import sys

import numpy as np

from ..compiler.build import compile_bench
from ..compiler.build import compile_model
from ..compiler.diagnostics import error
from ..compiler.fmi.export import export as write_fmu
from ..inputs import check_at, check_sets, read_data, user_parameters
from ..runtime.engine.plots import bode
from ..runtime.engine.plots import characteristic
from ..runtime.engine.plots import fitted
from ..runtime.errors import ModelError
from ..runtime.experiments import analysis
from ..runtime.experiments.analysis import linearize as linear_model
from ..runtime.experiments.fitting import Parameter
from ..runtime.experiments.fitting import fit as least_squares
from .commands import model_error, parse_sets, report_warnings


def _bench(args, inputs, outputs=None):
    compiled = compile_bench(args.file, args.component, inputs, outputs, lib=args.lib)
    report_warnings(compiled.warnings, args.strict)
    return compiled.module


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise error(f"{what}: `{text}` is not a number") from None
    if not math.isfinite(value):
        raise error(f"{what}: the value must be a finite number, not `{text}`")
    return value


def _g(value: float, digits: int = 4) -> str:
    return format(float(value), f".{digits}g")


def _time_note(model) -> None:
    """A steady state of a model that changes in time is one at its start: say so."""
    if model.TIME_PLACES:
        file, line, _ = model.TIME_PLACES[0]
        print(f"polesynth: note: the model depends on time ({file}:{line}); its steady states "
              "are those at the start of the run, its sources held there", file=sys.stderr)


# ---- linearize ---------------------------------------------------------------------------------


def linearize(args) -> int:
    if args.out and not args.out.endswith(".npz"):
        raise error(f"--out {args.out}: the linear model is written as NumPy (.npz)")
    if args.time is not None and args.steady:
        raise error("--steady and --time exclude each other: linearize at the steady state or "
                    "at a time of a run")
    model = _bench(args, args.input or [], args.output or None)
    at = check_at(model, parse_sets(args.at))
    time = None if args.time is None else _number(args.time, "--time")
    if time is not None:
        held = [n for n in at if n in model.INPUTS]
        if held:
            raise error(f"--at {held[0]}: with --time the inputs take the values of the run "
                        "(a source as written; an undetermined input its operating value); "
                        "set the parameters only")
    if time is None:
        _time_note(model)
    try:
        lin = linear_model(model, at, time)
    except ModelError as exc:
        raise model_error(exc) from None
    held_note(lin.held)
    if args.out:
        _write_npz(lin, args.out)
    if args.format == "json":
        print(json.dumps({
            "states": lin.states, "inputs": lin.inputs, "outputs": lin.outputs,
            "A": lin.A.tolist(), "B": lin.B.tolist(), "C": lin.C.tolist(), "D": lin.D.tolist(),
            "eigenvalues": [[float(v.real), float(v.imag)] for v in lin.eigenvalues],
        }))
    else:
        sys.stdout.write(linear_text(lin, model))
    if args.out:
        print(f"wrote {args.out}", file=sys.stderr if args.format == "json" else sys.stdout)
    return 0


def _write_npz(lin, path: str) -> None:
    with open(path, "wb") as f:
        np.savez(f, A=lin.A, B=lin.B, C=lin.C, D=lin.D, states=np.array(lin.states, dtype=str),
                 inputs=np.array(lin.inputs, dtype=str),
                 outputs=np.array(lin.outputs, dtype=str), x=lin.x, u=lin.u, y=lin.y,
                 time=lin.t, eigenvalues=lin.eigenvalues)


def _with_unit(name: str, units: dict) -> str:
    return f"{name} [{units[name]}]" if name in units else name


def held_note(held) -> None:
    """Say which states the steady state left out (they feed nothing but their own chain)."""
    if held:
        names = ", ".join(f"`{n}`" for n in held)
        print(f"polesynth: note: {names} left out of the steady state: no other state's "
              f"derivative depends on {'it' if len(held) == 1 else 'them'}, so "
              f"{'it moves' if len(held) == 1 else 'they move'} on at the operating point "
              "(held at the start's value)", file=sys.stderr)


def linear_text(lin, model) -> str:
    where = "its steady state" if lin.steady else "a time of its run"
    how = "exact, from the generated derivatives" if lin.exact else \
        "by central differences: a host function has no derivatives"
    lines = [f"linear model of `{lin.component}` at {where}, t = {_g(lin.t)} s ({how})",
             "  dx/dt = A x + B u,  y = C x + D u  (deviations from the operating point)",
             "operating point: " + ", ".join(
                 f"{n} = {_g(v, 6)}" + (f" {lin.units[n]}" if n in lin.units else "")
                 for n, v in zip(lin.inputs + lin.states, list(lin.u) + list(lin.x))),
             f"states ({len(lin.states)}): " + ", ".join(_with_unit(n, lin.units)
                                                         for n in lin.states),
             f"inputs ({len(lin.inputs)}): " + ", ".join(_with_unit(n, lin.units)
                                                         for n in lin.inputs)]
    for name, (text, place) in model.SOURCES.items():
        lines.append(f"  {name}: its source `{text}` ({place[0]}:{place[1]}) set aside")
    lines += [
             f"outputs ({len(lin.outputs)}): " + ", ".join(_with_unit(n, lin.units)
                                                           for n in lin.outputs)]
    for title, matrix, rows, columns in (("A", lin.A, lin.states, lin.states),
                                         ("B", lin.B, lin.states, lin.inputs),
                                         ("C", lin.C, lin.outputs, lin.states),
                                         ("D", lin.D, lin.outputs, lin.inputs)):
        lines += ["", f"{title} ="] + _matrix(matrix, rows, columns)
    lines += ["", "eigenvalues: natural frequency, damping"]
    for v in lin.eigenvalues:
        value = _g(v.real) if v.imag == 0 else \
            f"{_g(v.real)} {'-' if v.imag < 0 else '+'} {_g(abs(v.imag))}j"
        wn = abs(v)
        if wn == 0:
            lines.append(f"  {value:<26} (at rest: an integrator)")
            continue
        lines.append(f"  {value:<26} {_g(wn / (2 * math.pi))} Hz ({_g(wn)} rad/s), damping "
                     f"{_g(-v.real / wn, 3)}" + ("  (unstable)" if v.real > 0 else ""))
    return "\n".join(lines) + "\n"


def _matrix(matrix, rows, columns) -> list[str]:
    if not rows or not columns:
        return ["  (empty)"]
    cells = [[_g(v) for v in row] for row in matrix]
    width = max([len(c) for c in columns] + [len(c) for row in cells for c in row]) + 2
    label = max(len(r) for r in rows) + 2
    out = [" " * label + "".join(c.rjust(width) for c in columns)]
    for name, row in zip(rows, cells):
        out.append(f"  {name}".ljust(label) + "".join(c.rjust(width) for c in row))
    return out


# ---- freqresp ----------------------------------------------------------------------------------


def freqresp(args) -> int:
    if args.out and not args.out.endswith(".csv"):
        raise error(f"--out {args.out}: the response is written as CSV (.csv)")
    if args.plot and not args.plot.endswith((".png", ".svg")):
        raise error(f"--plot {args.plot}: the plot file ends in .png or .svg")
    model = _bench(args, [args.input], [args.output])
    at = check_at(model, parse_sets(args.at))
    low = None if args.low is None else _number(args.low, "--from")
    high = None if args.high is None else _number(args.high, "--to")
    amplitude = None if args.amplitude is None else _number(args.amplitude, "--amplitude")
    if amplitude is not None and not amplitude > 0:
        raise error(f"--amplitude {args.amplitude}: the amplitude must be positive")
    time = None if args.time is None else _number(args.time, "--time")
    if time is not None and amplitude is not None:
        raise error(f"--time {args.time}: a response measured by simulation (--amplitude) "
                    "starts from a steady state; leave out one of the two")
    points = args.points if args.points is not None else (200 if amplitude is None else 30)
    if points < 2:
        raise error(f"--points {points}: at least 2 frequencies")
    try:
        lin = analysis.linearize(model, at, time)
        held_note(lin.held)
        default_low, default_high = analysis.default_range(lin)
        low = default_low if low is None else low
        high = default_high if high is None else high
        if not 0 < low < high:
            raise error(f"--from {_g(low)} --to {_g(high)}: the range runs from a positive "
                        "frequency up to a higher one")
        frequencies = np.logspace(math.log10(low), math.log10(high), points)
        if amplitude is None:
            response = analysis.linear_response(lin, args.input, args.output, frequencies)
        else:
            response = analysis.simulated_response(model, at, args.input, args.output,
                                                   frequencies, amplitude, lin)
    except ModelError as exc:
        raise model_error(exc) from None
    units = model.UNITS
    ratio = f" [{units.get(args.output, '1')}/{units.get(args.input, '1')}]" \
        if args.output in units or args.input in units else ""
    print(f"frequency response of `{args.output}` to `{args.input}` by {response.how}, "
          f"{_g(low)} .. {_g(high)} Hz, {points} frequencies")
    if response.static:
        gain = response.reference.real
        what = "static gain" if amplitude is None else f"static gain over +-{_g(amplitude)}"
        print(f"{what}: {_g(gain)}{ratio} ({_g(20 * math.log10(abs(gain)))} dB)")
    for what, label in (("db", "-3 dB"), ("phase", "-90 deg")):
        found = response.crossing(what)
        print(f"{label} at {format(found, '.6g')} Hz" if found is not None else
              f"{label}: none between {_g(low)} and {_g(high)} Hz")
    if args.out:
        _write_response(response, args.out)
        print(f"wrote {args.out}")
    if args.plot:
        bode([response], args.plot, f"{model.COMPONENT}: {args.output} / {args.input}")
        print(f"wrote {args.plot}")
    return 0


def _write_response(response, path: str) -> None:
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["frequency", "magnitude_db", "phase_deg"])
        for row in zip(response.frequencies, response.magnitude_db, response.phase_deg):
            out.writerow([format(v, ".12g") for v in row])


# ---- steady ------------------------------------------------------------------------------------

_LINSPACE = re.compile(r"^\s*linspace\s*\(([^,]+),([^,]+),([^,]+)\)\s*$")
_LIST = re.compile(r"^\s*\[(.*)\]\s*$")


def parse_sweep(text: str) -> tuple[str, np.ndarray]:
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise error(f"--sweep `{text}`: write it as NAME=linspace(a, b, n) or NAME=[a, b, ...]")
    found = _LINSPACE.match(values)
    if found:
        a, b = (_number(v.strip(), f"--sweep {name}") for v in found.groups()[:2])
        n = _number(found.group(3).strip(), f"--sweep {name}")
        if not n.is_integer() or n < 1:
            raise error(f"--sweep {name}: the number of points must be a whole number of at "
                        f"least 1, not {found.group(3).strip()}")
        return name, np.linspace(a, b, int(n))
    found = _LIST.match(values)
    if found and found.group(1).strip():
        return name, np.array([_number(v.strip(), f"--sweep {name}")
                               for v in found.group(1).split(",")])
    raise error(f"--sweep {name}: `{values.strip()}` is neither linspace(a, b, n) nor a list "
                "[a, b, ...]")


def steady(args) -> int:
    if args.out and not args.out.endswith(".csv"):
        raise error(f"--out {args.out}: the steady states are written as CSV (.csv)")
    if args.plot and not args.plot.endswith((".png", ".svg")):
        raise error(f"--plot {args.plot}: the plot file ends in .png or .svg")
    name, points = parse_sweep(args.sweep)
    record = [r.strip() for item in args.record for r in item.split(",") if r.strip()] or None
    model = _bench(args, [], record)
    if name not in user_parameters(model) and name not in model.INPUTS:
        model = _bench(args, [name], record)
    at = check_at(model, parse_sets(args.at))
    if name in at:
        raise error(f"--at {name}: `{name}` is the swept one")
    check_at(model, {name: 0.0}, "--sweep")
    record = list(model.OUTPUTS) if record is None else record
    _time_note(model)
    try:
        values, table, held = analysis.steady_sweep(model, at, name, points, record)
        held_note(held)
    except ModelError as exc:
        raise model_error(exc) from None
    units = model.UNITS
    columns = [name] + record
    print(f"steady states of `{model.COMPONENT}` over {name} = {_g(values[0])} .. "
          f"{_g(values[-1])} ({len(values)} points, each from the last)")
    header = [_with_unit(c, units) for c in columns]
    rows = [[_g(v + 0.0, 6) for v in [values[k]] + [table[r][k] for r in record]]
            for k in range(len(values))]
    widths = [max(len(h), *(len(r[i]) for r in rows)) + 2 for i, h in enumerate(header)]
    print("".join(h.rjust(w) for h, w in zip(header, widths)))
    for row in rows:
        print("".join(c.rjust(w) for c, w in zip(row, widths)))
    if args.out:
        with open(args.out, "w", newline="") as f:
            out = csv.writer(f)
            out.writerow(columns)
            for k in range(len(values)):
                out.writerow([format(v, ".12g") for v in [values[k]] +
                              [table[r][k] for r in record]])
        print(f"wrote {args.out}")
    if args.plot:
        characteristic(values, table, name, units, args.plot, model.COMPONENT)
        print(f"wrote {args.plot}")
    return 0


# ---- fit ---------------------------------------------------------------------------------------


def parse_param(text: str):
    """`NAME`, `NAME=start` or `NAME=start:lo:hi`."""
    name, sep, rest = text.partition("=")
    name = name.strip()
    if not name:
        raise error(f"--param `{text}`: write it as NAME, NAME=start or NAME=start:lo:hi")
    if not sep:
        return Parameter(name, math.nan)
    parts = rest.split(":")
    if len(parts) not in (1, 3):
        raise error(f"--param {name}: `{rest}` is neither a start value nor start:lo:hi")
    start = _number(parts[0], f"--param {name}")
    if len(parts) == 1:
        return Parameter(name, start)
    low, high = (float(p) if p.strip() else math.inf * sign
                 for p, sign in ((parts[1], -1), (parts[2], 1)))
    if not low < high or not low <= start <= high:
        raise error(f"--param {name}: the bounds must hold the start, lo <= start <= hi, with "
                    f"lo < hi (not {rest})")
    return Parameter(name, start, low, high)


def fit(args) -> int:
    if args.plot and not args.plot.endswith((".png", ".svg")):
        raise error(f"--plot {args.plot}: the plot file ends in .png or .svg")
    compiled = compile_model(args.file, args.component, "run", lib=args.lib)
    report_warnings(compiled.warnings, args.strict)
    model = compiled.module
    fixed = parse_sets(args.set)
    parameters = [parse_param(p) for p in args.param]
    swept = {sw[0] for sw in model.sweeps(model.parameters(fixed))}
    for p in parameters:
        check_sets(model, {p.name: 0.0})
        if p.name in fixed:
            raise error(f"--param {p.name}: it is fitted, so --set cannot fix it")
        if p.name in swept:
            raise error(f"--param {p.name}: it is swept by the simulate block, one value per "
                        "member; a fitted parameter is one value for every member")
    check_sets(model, {**fixed, **{p.name: 0.0 for p in parameters}})
    defaults = model.parameters(fixed)
    for p in parameters:
        if math.isnan(p.start):
            p.start = float(np.ravel(defaults[p.name])[0])
    times, data = read_data(args.data)
    try:
        result = least_squares(model, times, data, parameters, fixed, args.backend,
                               args.starts)
    except ModelError as exc:
        raise model_error(exc) from None
    units = model.UNITS
    count = sum(int(np.isfinite(data[c]).sum()) for c in result.columns)
    print(f"fitted `{model.COMPONENT}` to {len(result.columns)} column"
          f"{'s' if len(result.columns) != 1 else ''} of {args.data} ({count} values), "
          f"{result.runs} runs" + (f", {len(result.starts)} start points" if
                                   len(result.starts) > 1 else ""))
    width = max(len(p.name) for p in parameters)
    best = result.starts[0][0]
    for p, value, se, first in zip(parameters, result.values, result.errors, best):
        unit = f" {units[p.name]}" if p.name in units else ""
        what = "standard error" if result.reliable else "standard error: unreliable, see below"
        print(f"  {p.name.ljust(width)} = {_g(value, 6)} +- {_g(se, 2)}{unit}  "
              f"({what}; started at {_g(first, 6)})")
    print(f"residual: rms {_g(result.spread, 3)} of the data's spread")
    for c in result.columns:
        record = c.partition("[")[0]
        unit = f" {units[record]}" if record in units else ""
        print(f"  {c}: rms {_g(result.rms[c], 3)}{unit}")
    for warning in result.warnings:
        print(f"polesynth: warning: the fit does not explain the data, so its standard errors "
              f"mean little: {warning}; try --starts N (another minimum), or a model that "
              "holds what the data show", file=sys.stderr)
    ignored = [c for c in data if c not in result.columns]
    if ignored:
        print("not recorded, so not fitted: " + ", ".join(ignored), file=sys.stderr)
    if args.plot:
        fitted(result, args.plot, model.COMPONENT, units)
        print(f"wrote {args.plot}")
    return 0


# ---- export ------------------------------------------------------------------------------------


def export(args) -> int:
    if not args.output.endswith(".fmu"):
        raise error(f"-o {args.output}: an FMU's file ends in .fmu")
    kinds = ("me", "cs") if args.kind == "both" else (args.kind,)
    try:
        done = write_fmu(args.file, args.component, args.output, kinds, lib=args.lib,
                         fmi=args.fmi, source_only=args.source_only)
    except ModelError as exc:
        raise model_error(exc) from None
    what = {"me": "Model Exchange", "cs": "Co-Simulation"}
    counts = done.counts
    print(f"wrote {args.output}: FMI {args.fmi}, {' and '.join(what[k] for k in kinds)}; "
          f"{counts['parameters']} parameters ({counts['following']} following others "
          "until set), "
          f"{counts['inputs']} inputs, {counts['states']} states, {counts['tears']} tears, "
          f"{counts['indicators']} event indicators")
    if done.binary:
        print(f"  the binary for this platform: {done.binary}; the C sources in sources/")
    else:
        print("  the C sources only (sources/), as asked: build them with an FMU importer's "
              "tools" + (" (sources/buildDescription.xml)" if args.fmi == "3.0" else ""))
    return 0
