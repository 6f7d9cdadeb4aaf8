"""A model for notebooks and scripts: one component of a spec, compiled when first needed, with
its runs, goals, plan and analyses as methods. Errors are raised as `SpecError` (about the
spec) or `ModelError` (about a run)."""

from __future__ import annotations

import html
import json
import os
from dataclasses import dataclass

import numpy as np

from polesynth.compiler.build import compile_bench, compile_model
from polesynth.compiler.diagnostics import error
from polesynth.inputs import (RUN_SETTINGS, check_at, check_display, check_sets, check_settings,
                              parse_inputs, read_data)
from polesynth.runtime.engine.results import Results
from polesynth.runtime.experiments import analysis, studies
from polesynth.runtime.experiments.analysis import linearize, steady_sweep
from polesynth.runtime.experiments.fitting import Parameter as Fitted
from polesynth.runtime.experiments.fitting import fit
from polesynth.runtime.simulation import compute as evaluate_goal
from polesynth.runtime.simulation import run as simulate


@dataclass(frozen=True)
class Parameter:
    default: float | None  # None: it has none, and a run needs a value
    unit: str | None
    doc: str


class Model:
    def __init__(self, path: str, component: str | None = None, lib=()):
        self.path = str(path)
        self.component = component
        # the library directories searched before POLESYNTH_PATH's; one may be given alone
        self.lib = (str(lib),) if isinstance(lib, (str, os.PathLike)) else \
            tuple(str(d) for d in lib or ())
        self._compiled = None
        self._plan = None

    @property
    def module(self):
        """The generated module of the dynamics, compiled when first needed (a component with
        only goals has none, and is used through `compute`)."""
        if self._compiled is None:
            self._compiled = compile_model(self.path, self.component, "run", lib=self.lib)
        return self._compiled.module

    @property
    def warnings(self):
        return self.module and self._compiled.warnings

    @property
    def parameters(self) -> dict[str, Parameter]:
        """Every settable parameter: its default (following the others' defaults), unit and
        documentation."""
        module = self.module
        defaults = module.parameters({n: 0.0 for n in module.REQUIRED})
        docs = module.DOCS
        return {name: Parameter(None if name in module.REQUIRED else _number(defaults[name]),
                                module.UNITS.get(name), docs.get(name, ""))
                for name in module.SETTABLE}

    def run(self, values: dict[str, float] | None = None, backend: str | None = None,
            record: list[str] | None = None, display: dict[str, str] | None = None,
            inputs: dict[str, str] | None = None, **more: float) -> Results:
        """Simulate as the `simulate` block says; the keywords that are settings (`stop`,
        `rtol`, ...: RUN_SETTINGS) override the block's, `record` its list; `values` (or the
        other keywords) override parameters (a parameter named like a setting: in `values`);
        `display` ({"sv.z": "mm"}) shows variables in display units in the summary and the
        plots (the data stay SI); `inputs` ({"sv.U": "voltage.csv:U"}) drives variables from
        time tables, as `--input` does."""
        settings = {n: v for n, v in more.items() if n in RUN_SETTINGS}
        given = _given(values, {n: v for n, v in more.items() if n not in RUN_SETTINGS})
        drives = parse_inputs(f"{n}={t}" for n, t in (inputs or {}).items())
        module = self.module if record is None and "stop" not in settings and not drives \
            else compile_model(self.path, self.component, "run",
                               record=list(record) if record is not None else None,
                               needs_simulate="stop" not in settings, lib=self.lib,
                               drives=drives).module
        check_sets(module, given)
        check_settings(module, settings, lambda name: f"run({name}={settings[name]!r})")
        shown = check_display(module, [f"{n}={u}" for n, u in (display or {}).items()],
                              "display")
        results = simulate(module, given, backend=backend, settings=settings)
        results.display = shown
        return results

    def study(self, values: dict[str, float] | None = None, out: str | None = None,
              workers: int | None = None, scheduler: str | None = None, resume: bool = False,
              chunk: int | None = None, trajectories: bool = False, backend: str | None = None):
        """The members of the sweeps in chunks (docs/studies.md): on a local Dask cluster of
        `workers` processes or that of `scheduler`, else here; into the results folder `out`
        (streaming summary, resumable), else gathered. A runtime.experiments.studies.Study: `.results` when
        gathered, else `.summary`."""
        given = _given(values, {})
        check_sets(self.module, given)
        return studies.run_study(self.module, given, chunk or studies.CHUNK, workers, scheduler,
                                 out, resume, trajectories, backend, spec=self.path)

    def compute(self, goal: str | None = None, values: dict[str, float] | None = None,
                **more: float) -> dict[str, float]:
        """Solve a goal ("a, b -> c", or the component's only goal) for the given values."""
        compiled = compile_model(self.path, self.component, "compute", goal, lib=self.lib)
        model = compiled.module
        given = _given(values, more)
        check_sets(model, given, model.GOAL_INPUTS)
        return evaluate_goal(model, given)

    @property
    def plan(self) -> dict:
        """The plan of the dynamics as data, as `polesynth plan --format json` prints it."""
        if self._plan is None:
            self._plan = json.loads(_plan_output(self.path, self.component, "json", self.lib))
        return self._plan

    def plan_text(self) -> str:
        return _plan_output(self.path, self.component, "text", self.lib)

    # ---- analyses (see runtime/analysis and docs/analysis.md) ---------------------------

    def bench(self, inputs=(), outputs=None):
        """The test bench's module of the analyses: the component driven through `inputs`
        (and whatever it leaves undetermined), recording `outputs`."""
        return compile_bench(self.path, self.component, list(inputs),
                             list(outputs) if outputs is not None else None, lib=self.lib).module

    def linearize(self, inputs=(), outputs=None, at: dict | None = None,
                  time: float | None = None):
        """A, B, C, D at the steady state with `at` (parameters and inputs), or at `time` of
        a run of the model as written."""
        bench = self.bench(inputs, outputs)
        return linearize(bench, check_at(bench, dict(at or {})), time)

    def freqresp(self, input: str, output: str, frequencies=None, amplitude: float | None = None,
                 at: dict | None = None):
        """The frequency response of `output` to `input` at `frequencies` (Hz; default: a
        decade beyond the modes on either side), from the linear model, or by simulation with
        a sine of `amplitude`."""
        bench = self.bench([input], [output])
        at = check_at(bench, dict(at or {}))
        lin = analysis.linearize(bench, at)
        if frequencies is None:
            low, high = analysis.default_range(lin)
            frequencies = np.logspace(np.log10(low), np.log10(high), 200)
        if amplitude is None:
            return analysis.linear_response(lin, input, output, frequencies)
        return analysis.simulated_response(bench, at, input, output, frequencies, amplitude,
                                           lin)

    def steady(self, name: str, values, record=None, at: dict | None = None):
        """The steady states over `values` of `name` (a parameter or an input), by
        continuation: (values, {recorded name: array})."""
        bench = self.bench([], record)
        if name not in bench.SETTABLE and name not in bench.INPUTS:
            bench = self.bench([name], record)
        at = check_at(bench, dict(at or {}))
        check_at(bench, {name: 0.0})
        values, table, _ = steady_sweep(bench, at, name, values, list(record or bench.OUTPUTS))
        return values, table

    def fit(self, data, parameters: dict, fixed: dict | None = None, starts: int = 1):
        """Least squares of the recorded variables against `data` (a CSV's path, or a dict
        with "time" and columns named as a run writes them). `parameters`: name -> start, or
        (start, low, high); from `starts` start points (the best kept). The result's
        `.warnings` say where the residuals show that the model misses the data (then
        `.reliable` is False and the standard errors mean little)."""
        if isinstance(data, dict):
            times = np.asarray(data["time"], dtype=float)
            columns = {k: np.asarray(v, dtype=float) for k, v in data.items() if k != "time"}
        else:
            times, columns = read_data(str(data))
        chosen = [Fitted(n, *(v if isinstance(v, (tuple, list)) else (v,)))
                  for n, v in parameters.items()]
        fixed = dict(fixed or {})
        check_sets(self.module, {**fixed, **{p.name: p.start for p in chosen}})
        if not (isinstance(starts, int) and starts >= 1):
            raise error(f"starts={starts!r}: at least 1 start point")
        return fit(self.module, times, columns, chosen, fixed, starts=starts)

    # ---- display ----------------------------------------------------------------------------

    def __repr__(self) -> str:
        return f"<polesynth model {self.module.COMPONENT} of {self.path}>"

    def _repr_html_(self) -> str:
        """In Jupyter: the plan's summary and the parameters."""
        summary = "\n".join(self.plan_text().splitlines()[:4])
        esc = html.escape
        rows = "".join(
            f"<tr><td><code>{esc(n)}</code></td>"
            f"<td>{'(none)' if p.default is None else format(p.default, '.6g')}</td>"
            f"<td>{esc(p.unit or '')}</td><td>{esc(p.doc)}</td></tr>"
            for n, p in self.parameters.items())
        return (f"<div><b>{html.escape(self.module.COMPONENT)}</b> "
                f"<small>{html.escape(self.path)}</small><pre>{html.escape(summary)}</pre>"
                "<details><summary>parameters</summary><table><tr><th>name</th><th>default</th>"
                f"<th>unit</th><th>doc</th></tr>{rows}</table></details>"
                # a notebook shows the richest repr only: the diagram goes into this one too
                f"<details open><summary>scheme</summary>{self._repr_svg_()}</details></div>")

    def _repr_svg_(self) -> str:
        """In Jupyter: the component's scheme, as `polesynth diagram` draws it."""
        # deferred: the diagram loads the spec with the compiler's front end, which a model
        # run from the cache does not import
        from polesynth.diagram.draw import diagram_svg
        return diagram_svg(self.path, self.component, self.lib)


def _number(value):
    return float(np.ravel(value)[0]) if np.ndim(value) else float(value)


def _plan_output(path: str, component: str | None, form: str, lib=()) -> str:
    # deferred: the compiler's passes (sympy) take 0.3 s to import, which a model run from
    # the cache does not need
    from polesynth.compiler.front.resolve import load_program
    from polesynth.compiler import compiling
    from polesynth.compiler.pipeline import DYNAMICS, planned_system
    from polesynth.compiler.plan import plan_text as plan_format

    with compiling():
        program, _ = load_program(path, lib)
        system, plan = planned_system(program, program.component(component), DYNAMICS,
                                      import_hosts=False)
    if form == "json":
        return plan_format.to_json(plan, system)
    return plan_format.text(plan, system)


def _given(values, more: dict) -> dict:
    if values is not None and not isinstance(values, dict):
        raise error(f"the values are a dict of parameter names to numbers, not a "
                    f"{type(values).__name__}")
    return {**(values or {}), **more}


def load(path, component: str | None = None, lib=()) -> Model:
    """The model of `component` (default: the last one) of the spec at `path`; `lib`: library
    directories, searched for `import NAME;` before POLESYNTH_PATH and the standard library."""
    return Model(path, component, lib)
