"""FMI 2.0 export: a component as an FMU for Model Exchange and Co-Simulation.

The FMU computes what `polesynth run` computes, from the same source: the test bench's
generated module (the plan emitted; see opening: the variables the component leaves
undetermined are the FMU's inputs) is traced into CasADi expressions as the native backend
traces it, the parameters too, and CasADi writes the model's functions as C (model.c). A C
wrapper (fmi2.c.j2) implements the FMI 2.0 API on them: the loop blocks' tears solved
by Newton's method at every evaluation, the `if` modes held between events, the event
iteration of the `when`s and the discrete equations round by round as the runtime's event loop
has it, the start problem, and a Rosenbrock method for Co-Simulation. Integer and Boolean
parameters and discrete variables are the FMU's Integers and Booleans. Where a C compiler is
present, the binary for this platform is built; without one the FMU holds the sources only.
"""

from __future__ import annotations

import datetime
import os
import platform
import shutil
import subprocess
import tempfile
import uuid
import zipfile
from xml.sax.saxutils import quoteattr

import numpy as np
from jinja2 import Environment, FileSystemLoader

from ...runtime import limits, model_api, newton
from ...runtime.native import trace as trace_module
from ...runtime.native.machine_code import c_compiler
from ...runtime.engine.results import write_atomically
from ...runtime.simulation import member_start, read_settings, run
from .. import __version__
from ..build import compile_bench
from ..diagnostics import error
from ..emit.emit import comment_text
from ..front.resolve import load_program
from .. import compiling
from ..pipeline import reduced_system

_TEMPLATES = os.path.dirname(__file__)


class Exported:
    def __init__(self, path: str, binary: str | None, why_not: str | None, counts: dict):
        self.path, self.binary, self.why_not, self.counts = path, binary, why_not, counts


def export(file: str, component: str | None, path: str, kinds=("me", "cs"), lib=()) -> Exported:
    """The FMU of `component` of `file` (packages also from the library directories `lib`)."""
    _refuse_hosts(file, component, lib)
    model = compile_bench(file, component, [], None, lib=lib).module
    graph = _Graph(model)
    identifier = "".join(ch if ch.isalnum() or ch == "_" else "_" for ch in model.COMPONENT)
    work = tempfile.mkdtemp(prefix="polesynth-fmu-")
    try:
        sources = os.path.join(work, "sources")
        os.makedirs(sources)
        graph.generate_c(sources, identifier, file, model)
        binary, why_not = _build(sources, work, identifier)
        description = model_description(model, graph, identifier, kinds)
        with open(os.path.join(work, "modelDescription.xml"), "w") as f:
            f.write(description)
        _zip(work, path)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    counts = {"parameters": len(graph.independent) + len(graph.derived),
              "following": len(graph.derived),
              "inputs": len(model.INPUTS), "states": len(model.STATES),
              "tears": graph.nz, "indicators": graph.ni, "whens": graph.nw}
    return Exported(path, binary, why_not, counts)


def _refuse_hosts(file: str, component: str | None, lib) -> None:
    """What an FMU cannot carry, refused before the bench is compiled (that would import the
    host modules): host functions, and delays (the FMU's C keeps no past)."""
    with compiling():
        program, _ = load_program(file, lib)
        system = reduced_system(program, program.component(component), import_hosts=False)
    for relation in system.relations:
        raise error(f"this relation calls the host function `{relation.template.module}."
                    f"{relation.template.func}`, which an FMU cannot carry (it is Python): an "
                    "FMU holds the model's equations as C", relation.span)
    for node, span in system.delays:
        raise error("the model cannot be exported as an FMU yet: `delay` reads the run's past, "
                    "which the FMU's C does not keep; run it with `polesynth run`", span)


# ---- the graph -----------------------------------------------------------------------------------


class _Round:
    """The `want` of a traced round of the event iteration: "round", and `want == "initial"`
    (what initial() is in a round) the symbol of the C's flag instead of a constant."""

    def __init__(self, initial):
        self.initial = initial

    def __eq__(self, other):
        return self.initial if other == "initial" else other == "round"

    __hash__ = None


class _Graph:
    """The model traced with symbols for the time, the states, the tears, the parameters, the
    inputs and the modes; the functions of the FMU, all of (t, x, z, theta, u, modes)."""

    def __init__(self, model):
        ca = self.ca = trace_module.load_casadi()
        trace = trace_module.Trace(ca)
        namespace = trace_module.traced_namespace(model, trace)
        own = [n for n in model.SETTABLE if not model_api.is_bench_parameter(n)]
        self.inputs = list(model.INPUTS)
        missing = list(model.REQUIRED)
        if missing:
            raise error(f"parameter `{missing[0]}` has no default; an FMU's parameters need "
                        "start values: give it one in the spec")
        self.independent = [n for n in own if n not in model.DERIVED]
        self.derived = [n for n in own if n in model.DERIVED]
        defaults = model.parameters({})
        # every parameter is the FMU's: those that follow others (`Spool sp(E = E)`) follow
        # them as on `--set`, until the importer sets them
        self.theta_start = [float(np.ravel(defaults[n])[0])
                            for n in self.independent + self.derived]
        self.u_start = [float(np.ravel(defaults[f"op({n})"])[0]) for n in self.inputs]
        settings = read_settings(model, defaults, {"stop": defaults_stop(model, defaults)})
        self.settings = settings
        self.steady = settings.init == "steady"

        t, initial = ca.SX.sym("t"), ca.SX.sym("initial")
        x = ca.SX.sym("x", len(model.STATES))
        theta = ca.SX.sym("theta", len(self.independent) + len(self.derived))
        u = ca.SX.sym("u", len(self.inputs))
        bench_values = {}
        for k, n in enumerate(self.inputs):
            bench_values[f"op({n})"] = u[k]
            for kind in ("follow", "amplitude", "frequency"):
                if f"{kind}({n})" in model.SETTABLE:
                    bench_values[f"{kind}({n})"] = 0.0
        independent = {n: theta[k] for k, n in enumerate(self.independent)}
        given = {**independent, **{n: theta[len(self.independent) + k]
                                   for k, n in enumerate(self.derived)}, **bench_values}
        try:
            trace.holding = False
            following = namespace["parameters"]({**independent, **bench_values})
            p = namespace["parameters"](given)
            x0 = namespace["initial_state"](p)
            samples = namespace["samples"](p)
            trace.holding = True
            bound = namespace["bind"](p)
            env = trace_module.bound_env(bound)
            derivatives, records = namespace["evaluate"](env, t, ca.vertsplit(x), "record")
            crossings, conditions, rounds = [], [], ([], [], [])
            if model_api.has_events(model):
                trace.again = True
                crossings, conditions = namespace["evaluate"](env, t, ca.vertsplit(x), "events")
            if model.WHENS or model.DISCRETE_EQUATIONS:
                trace.again = True
                rounds = namespace["evaluate"](env, t, ca.vertsplit(x), _Round(initial))
            start = None
            if model.START_EQUATIONS and model.START_FREE:
                trace.again = True
                residuals, _, _ = namespace["evaluate"](env, t, ca.vertsplit(x), "start")
                start = [residuals[k] for k in model.START_ROWS]
        except trace_module.NotNative as exc:
            raise error(f"the model cannot be exported: {exc}") from None
        except Exception as exc:
            raise error(f"the model's code does not trace into C ({type(exc).__name__}: "
                        f"{exc})") from None

        sx = lambda v: v if isinstance(v, ca.SX) else ca.SX(float(v))  # noqa: E731
        z = ca.vertcat(*trace.tears) if trace.tears else ca.SX(0, 1)
        m = ca.vertcat(*trace.modes.values()) if trace.modes else ca.SX(0, 1)
        self.nx, self.nz, self.nm = len(model.STATES), len(trace.tears), len(trace.modes)
        self.ni = len(crossings)
        args = [t, x, z, theta, u, m]
        names = ["t", "x", "z", "theta", "u", "modes"]
        ode = ca.vertcat(*[sx(v) for v in derivatives]) if derivatives else ca.SX(0, 1)
        g = ca.vertcat(*trace.residuals) if trace.tears else ca.SX(0, 1)
        Jz = ca.densify(ca.jacobian(g, z)) if trace.tears else ca.SX(0, 0)

        def fn(name, outputs):
            return ca.Function(name, args, [ca.densify(o) for o in outputs], names,
                               [f"out{k}" for k in range(len(outputs))], {"cse": True})

        record = ca.vertcat(*[sx(v) for v in records]) if records else ca.SX(0, 1)
        fx, ft = ca.jacobian(ode, x), ca.jacobian(ode, t)
        if trace.tears:  # d der(x)/d(x, t) through the blocks: the tears move along
            fz = ca.jacobian(ode, z)
            fx = fx - ca.mtimes(fz, ca.solve(Jz, ca.jacobian(g, x)))
            ft = ft - ca.mtimes(fz, ca.solve(Jz, ca.jacobian(g, t)))
        derived_values = [sx(following[n]) for n in self.derived]
        self.functions = [
            fn("f_alg", [g, Jz]),
            fn("f_ode", [ode]),
            fn("f_out", [record]),
            fn("f_ind", [ca.vertcat(*[sx(c) for c in crossings]) if crossings else ca.SX(0, 1)]),
            fn("f_modes", [ca.vertcat(*[sx(v) for v in trace.mode_values])
                           if trace.modes else ca.SX(0, 1)]),
            fn("f_jac", [fx, ft]),
            fn("f_derived", [ca.vertcat(*derived_values) if derived_values else ca.SX(0, 1)]),
            fn("f_x0", [ca.vertcat(*[sx(v) for v in x0]) if len(x0) else ca.SX(0, 1)]),
            fn("f_cond", [ca.vertcat(*[sx(c) for c in conditions]) if conditions
                          else ca.SX(0, 1)]),
        ]
        # a round of the event iteration (model_api's "round"; initial() the flag `initial`,
        # true in the start instant's): the discrete equations' values with the round's `pre`
        # values (the states before it), the `when` conditions after them, the values the
        # bodies assign
        values, now, actions = rounds
        out = [sx(v) for v in values] + [sx(c) for c in now] + \
            [sx(v) for row in actions for v in row]
        self.functions.append(ca.Function(
            "f_round", args + [initial], [ca.densify(ca.vertcat(*out)) if out else ca.SX(0, 1)],
            names + ["initial"], ["out0"], {"cse": True}))
        # what each value the bodies assign (f_round's last) does: (its `when`, the state it
        # sets, or -1: terminate)
        self.actions = [(k, target if kind != "terminate" else -1)
                        for k, (_, _, _, acts) in enumerate(model.WHENS)
                        for kind, target, _ in acts]
        self.nw = len(conditions)
        # the `sample(t0, dt)` instants: t0 and dt of each, and which `when` each drives
        self.functions.append(fn("f_samples", [ca.vertcat(*[sx(v) for pair in samples
                                                            for v in pair])
                                               if samples else ca.SX(0, 1)]))
        self.nsamples = len(samples)
        self.when_sample = [-1 if sample is None else sample
                            for _, _, sample, _ in model.WHENS]
        self.start_free = list(model.START_FREE) if start is not None else []
        if start is not None:
            free = ca.vertcat(*[x[k] for k in self.start_free])
            F = ca.vertcat(*[sx(r) for r in start], g)
            w = ca.vertcat(free, z)
            self.functions.append(fn("f_init", [F, ca.jacobian(F, w)]))
        else:
            self.functions.append(fn("f_init", [ca.SX(0, 1), ca.SX(0, 0)]))
        F = ca.vertcat(ode, g)
        self.functions.append(fn("f_steady", [F, ca.jacobian(F, ca.vertcat(x, z))]))
        self.z_start, self.z_scale, self.x_scale = _typical(model, trace.tear_names)
        # each state's scale as Modelica's `nominal`: importers take atol = rtol*nominal, and
        # the smallest nominal gives the spec's own atol at its rtol
        least = settings.atol / settings.rtol
        self.nominals = [max(float(v), least) if np.isfinite(v) else 1.0 for v in self.x_scale]
        self.guid = "{" + str(uuid.uuid4()) + "}"  # this export's: the binary's and the XML's
        # affine in the tears, with the `if`s' branches held (as between events): one step
        self.linear = not trace.tears or not ca.depends_on(Jz, z)
        self.record = list(model.RECORD)
        # f_out's values: the recorded ones, then the residuals and scales of the LEFTOVERS
        self.nr = len(records)
        self.typed = self.typed_variables(model)

    def typed_variables(self, model) -> dict[str, tuple[str, int, int]]:
        """The Integer and Boolean parameters and discrete variables: name -> (type, value
        reference in its type's numbering, where its value is: k >= 0 theta[k], else
        x[-1 - k]), parameters first."""
        places = {n: k for k, n in enumerate(self.independent + self.derived)}
        places.update({n: -1 - k for k, n in enumerate(model.STATES)})
        out, counts = {}, {"Integer": 0, "Boolean": 0}
        for name in sorted((n for n in model.TYPES if n in places),
                           key=lambda n: (places[n] < 0, abs(places[n]))):
            kind, place = model.TYPES[name], places[name]
            if kind == "Integer" and place >= 0 and abs(self.theta_start[place]) > 2**31 - 1:
                raise error(f"Integer parameter `{name}` = {self.theta_start[place]:.0f} does "
                            "not fit an FMU's Integer (fmi2Integer, 32 bits): give it a "
                            "smaller default")
            out[name] = (kind, counts[kind], place)
            counts[kind] += 1
        return out

    def generate_c(self, folder: str, identifier: str, spec: str, model) -> None:
        ca = self.ca
        generator = ca.CodeGenerator("model.c", {"with_header": True})
        for f in self.functions:
            generator.add(f)
        here = os.getcwd()
        try:
            os.chdir(folder)
            generator.generate()
        finally:
            os.chdir(here)
        shutil.copy(os.path.join(_TEMPLATES, "fmi2.h"), os.path.join(folder, "fmi2.h"))
        sizes = [(f.sz_arg(), f.sz_res(), f.sz_iw(), f.sz_w()) for f in self.functions]
        ns = len(self.start_free)
        outputs = self.output_columns(model)
        text = Environment(loader=FileSystemLoader(_TEMPLATES), keep_trailing_newline=True) \
            .get_template("fmi2.c.j2").render(
                identifier=identifier, component=model.COMPONENT, spec=comment_text(spec),
                version=__version__, newton=newton, event_rounds=limits.EVENT_ROUNDS,
                mode_rounds=limits.MODE_ROUNDS,
                nx=self.nx, nz=self.nz, np=len(self.independent), nd=len(self.derived),
                discrete=list(model.DISCRETE), nominals=_c_list(self.nominals),
                continuous=[k for k in range(self.nx) if k not in set(model.DISCRETE)],
                theta_size=len(self.independent) + len(self.derived),
                nu=len(self.inputs), nr=self.nr, nm=self.nm, ni=self.ni, ns=ns,
                nf=ns + self.nz, na=self.nx + self.nz,
                sz_arg=max(s[0] for s in sizes), sz_res=max(s[1] for s in sizes),
                sz_iw=max(s[2] for s in sizes), sz_w=max(s[3] for s in sizes),
                big=max(1, self.nx + self.nz, ns + self.nz),
                guid=self.guid, theta_start=_c_list(self.theta_start),
                u_start=_c_list(self.u_start), z_start=_c_list(self.z_start),
                w_scale=_c_list(list(self.x_scale) + list(self.z_scale)), linear=int(self.linear),
                nw=self.nw, na_=len(self.actions),
                act_when=", ".join(str(k) for k, _ in self.actions) or "0",
                act_target=", ".join(str(t) for _, t in self.actions) or "0",
                nsamples=self.nsamples,
                when_sample=", ".join(str(k) for k in self.when_sample) or "0",
                start_free=", ".join(str(k) for k in self.start_free) or "0",
                steady=int(self.steady), rtol=repr(self.settings.rtol),
                atol=repr(self.settings.atol),
                out_index=", ".join(str(k) for _, k in outputs) or "0", nout=len(outputs),
                **self.tables(model))
        with open(os.path.join(folder, "fmi2.c"), "w") as f:
            f.write(text)

    def tables(self, model) -> dict:
        """What the C needs besides the functions and the sizes: for the event iteration the
        state each discrete equation sets (in a round's order), each `when` row's statement
        (numbered from 0), branch and whether it may fire at the start, and the texts its
        errors name; where each Integer and Boolean is, by its value reference."""
        statements = {s: k for k, s in enumerate(dict.fromkeys(s for s, _, _ in model.BRANCHES))}
        return dict(
            int_ref=[ref for kind, _, ref in self.typed.values() if kind == "Integer"],
            bool_ref=[ref for kind, _, ref in self.typed.values() if kind == "Boolean"],
            nde=len(model.DISCRETE_EQUATIONS),
            eq_target=[index for index, _, _ in model.DISCRETE_EQUATIONS],
            nstatements=len(statements),
            w_statement=[statements[s] for s, _, _ in model.BRANCHES],
            w_branch=[b for _, b, _ in model.BRANCHES],
            w_at_start=[int(bool(a)) for _, _, a in model.BRANCHES],
            when_text=[_c_string(text) for text, _, _, _ in model.WHENS],
            when_place=[_c_string(f"{place[0]}:{place[1]}") if place else '""'
                        for _, place, _, _ in model.WHENS],
            state_name=[_c_string(n) for n in model.STATES])

    def output_columns(self, model) -> list[tuple[str, int]]:
        """The recorded outputs that are none of the states, derivatives and inputs: (name, its
        place among the recorded values)."""
        states = set(model.STATES)
        return [(n, self.record.index(n)) for n in model.OUTPUTS
                if n not in states and not (n.startswith("der(") and n[4:-1] in states)
                and n not in self.inputs]


def defaults_stop(model, p) -> float:
    raw = model.settings(p)
    return float(raw.get("stop", float(raw.get("start", 0.0)) + 1.0))


def _c_string(text: str) -> str:
    """A C string literal of `text` (its UTF-8 bytes; quotes, backslashes, `?` and the bytes
    outside printable ASCII escaped)."""
    return '"' + "".join(chr(b) if 32 <= b < 127 and chr(b) not in '"\\?' else f"\\{b:03o}"
                         for b in text.encode()) + '"'


def _c_list(values) -> str:
    return ", ".join(repr(float(v)) for v in values) or "0"


def _typical(model, names: list[str]):
    """(the tears where a run with the default parameters starts, the largest magnitude of
    each tear and of each state over that run): the FMU's first guess of the tears, and the
    scales below which Newton's steps are noise (Modelica's `nominal`)."""
    p = model.parameters({})
    s = read_settings(model, p, {"stop": defaults_stop(model, p)})
    evaluate = model.bind(p)
    x0 = member_start(model, evaluate, p, s)[:, 0]
    by_name = {name: ident for ident, name in model.NAMES.items()}

    def tears_at(t, x):
        every = evaluate(t, list(x), "all")
        return [float(np.ravel(every[by_name[n]])[0]) if by_name.get(n) in every else 0.0
                for n in names]

    start = tears_at(s.start, x0)
    z_scale, x_scale = np.abs(start), np.abs(x0)
    if "stop" in model.settings(p):
        results = run(model, {})  # the default backend: only the scales are wanted
        states = np.array([results.series[n][:, 0] for n in model.STATES]).T
        x_scale = np.maximum(x_scale, np.abs(states).max(axis=0))
        for k in np.linspace(0, len(results.times) - 1, min(len(results.times), 200)):
            k = int(k)
            z_scale = np.maximum(z_scale, np.abs(tears_at(results.times[k], states[k])))
    return start, list(z_scale), list(x_scale)


# ---- modelDescription.xml --------------------------------------------------------------------


def model_description(model, graph: _Graph, identifier: str, kinds) -> str:
    docs = model.DOCS
    units = model.UNITS
    rows, index = [], {}

    def variable(name, vr, causality, variability, real, initial=None, description=None):
        kind = "Real"
        if name in graph.typed:  # its type's own value reference; a start, no unit
            kind, vr, place = graph.typed[name]
            value = graph.theta_start[place] if place >= 0 else None
            real = "" if value is None else f' start="{int(value)}"' if kind == "Integer" \
                else f' start="{"true" if value else "false"}"'
        index[name] = len(rows) + 1
        attributes = f'name={quoteattr(name)} valueReference="{vr}" causality="{causality}" ' \
                     f'variability="{variability}"'
        if initial:
            attributes += f' initial="{initial}"'
        text = description if description is not None else docs.get(name, "")
        if text:
            attributes += f" description={quoteattr(text)}"
        rows.append(f"    <ScalarVariable {attributes}>\n      <{kind}{real}/>\n"
                    "    </ScalarVariable>")

    def unit(name):
        return f" unit={quoteattr(units[name])}" if name in units else ""

    np_, nd, nu, nx = len(graph.independent), len(graph.derived), len(graph.inputs), graph.nx
    for k, name in enumerate(graph.independent):
        variable(name, k, "parameter", "tunable", f' start="{graph.theta_start[k]!r}"'
                 + unit(name), "exact")
    for k, name in enumerate(graph.derived):
        variable(name, np_ + k, "parameter", "tunable",
                 f' start="{graph.theta_start[np_ + k]!r}"' + unit(name), "exact")
    for k, name in enumerate(graph.inputs):
        variable(name, np_ + nd + k, "input", "continuous",
                 f' start="{graph.u_start[k]!r}"' + unit(name))
    outputs = set(model.OUTPUTS)
    discrete = set(model.DISCRETE)  # held between events: no continuous states of the FMU
    for k, name in enumerate(model.STATES):
        if k in discrete:
            variable(name, np_ + nd + nu + k, "output" if name in outputs else "local",
                     "discrete", unit(name), "calculated")
            continue
        variable(name, np_ + nd + nu + k, "output" if name in outputs else "local",
                 "continuous", unit(name) + f' nominal="{graph.nominals[k]!r}"', "calculated")
    for k, name in enumerate(model.STATES):
        if k in discrete:
            continue
        der = f"der({name})"
        variable(der, np_ + nd + nu + nx + k, "output" if der in outputs else "local",
                 "continuous", f' derivative="{index[name]}"' + unit(der), "calculated",
                 f"time derivative of {name}")
    for k, (name, _) in enumerate(graph.output_columns(model)):
        variable(name, np_ + nd + nu + 2 * nx + k, "output", "continuous", unit(name),
                 "calculated")
    output_rows = [index[n] for n in model.OUTPUTS if n in index]
    derivative_rows = [index[f"der({s})"] for k, s in enumerate(model.STATES)
                       if k not in discrete]
    initial_rows = sorted(set(output_rows + derivative_rows + [
        index[s] for k, s in enumerate(model.STATES) if k not in discrete]))
    used_units = sorted({units[n] for n in index if n in units and n not in graph.typed})
    p = model.parameters({})
    s = graph.settings
    title = model.TITLE
    parts = ['<?xml version="1.0" encoding="UTF-8"?>',
             f'<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(model.COMPONENT)} '
             f'guid="{graph.guid}" description={quoteattr(title)} '
             f'generationTool="polesynth {__version__}" generationDateAndTime='
             f'"{datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}" '
             f'variableNamingConvention="structured" numberOfEventIndicators="{graph.ni}">']
    if "me" in kinds:
        parts.append(f'  <ModelExchange modelIdentifier="{identifier}" '
                     'completedIntegratorStepNotNeeded="true"/>')
    if "cs" in kinds:
        parts.append(f'  <CoSimulation modelIdentifier="{identifier}" '
                     'canHandleVariableCommunicationStepSize="true"/>')
    if used_units:
        parts.append("  <UnitDefinitions>")
        parts += [f"    <Unit name={quoteattr(u)}/>" for u in used_units]
        parts.append("  </UnitDefinitions>")
    stop = defaults_stop(model, p)
    step = float(np.ravel(model.settings(p).get("output", (stop - s.start) / 500))[0])
    parts.append(f'  <DefaultExperiment startTime="{s.start!r}" stopTime="{stop!r}" '
                 f'tolerance="{s.rtol!r}" stepSize="{step!r}"/>')
    parts.append("  <ModelVariables>")
    parts += rows
    parts.append("  </ModelVariables>")
    parts.append("  <ModelStructure>")
    for tag, items in (("Outputs", output_rows), ("Derivatives", derivative_rows),
                       ("InitialUnknowns", initial_rows)):
        if items:
            parts.append(f"    <{tag}>")
            parts += [f'      <Unknown index="{i}"/>' for i in items]
            parts.append(f"    </{tag}>")
    parts.append("  </ModelStructure>")
    parts.append("</fmiModelDescription>")
    return "\n".join(parts) + "\n"


# ---- building and packing ----------------------------------------------------------------------


def _platform() -> str:
    system = {"Linux": "linux", "Darwin": "darwin", "Windows": "win"}.get(platform.system(),
                                                                         "linux")
    bits = "64" if platform.architecture()[0] == "64bit" else "32"
    return system + bits


def _build(sources: str, work: str, identifier: str) -> tuple[str | None, str | None]:
    """The shared library for this platform, or (None, why not)."""
    cc = c_compiler()
    if cc is None:
        return None, "no C compiler found (cc, gcc or clang; or set CC)"
    platform = _platform()
    suffix = {"linux": ".so", "darwin": ".dylib", "win": ".dll"}[platform.rstrip("0123456789")]
    folder = os.path.join(work, "binaries", platform)
    os.makedirs(folder)
    target = os.path.join(folder, identifier + suffix)
    command = [cc, "-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o", target,
               os.path.join(sources, "fmi2.c"), os.path.join(sources, "model.c"), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        shutil.rmtree(os.path.join(work, "binaries"))
        return None, f"the C compiler failed: {done.stderr.strip()[:2000]}"
    return os.path.join("binaries", platform, identifier + suffix), None


def _zip(folder: str, path: str) -> None:
    def into(tmp):
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for root, _, files in os.walk(folder):
                for name in sorted(files):
                    full = os.path.join(root, name)
                    z.write(full, os.path.relpath(full, folder))

    write_atomically(path, into)
