"""The Python API, for notebooks and scripts:

    from polesynth.compiler.api import load
    model = load("specs/servovalve/fig4_step.spec")
    results = model.run({"Uamp": 4})          # Results: results["sv.z"] is (time, members)
    model.compute("u_in, u_out -> i", u_in=10, u_out=2)
    lin = model.linearize(inputs=["sv.U"], at={"sv.U": 4})    # Linear: lin.A, lin.B, ...
    resp = model.freqresp("sv.U", "sv.z", at={"sv.U": 4})     # Response: .magnitude_db, ...
    u, table = model.steady("sv.U", np.linspace(-10, 10, 21)) # the static characteristic
    fit = model.fit("measured.csv", {"tstep": 0.012})         # Fit: .values, .errors

Errors are raised as `SpecError` (about the spec) or `ModelError` (about a run).
"""

from __future__ import annotations

from ..runtime.results import Results
from ..runtime.simulation import compute as evaluate_goal
from ..runtime.simulation import run as simulate
from .build import compile_model
from .commands import _check_sets


class Model:
    def __init__(self, path: str, component: str | None = None):
        self.path = path
        self.component = component
        self._compiled = None

    @property
    def module(self):
        """The generated module of the dynamics, compiled when first needed (a component with
        only goals has none, and is used through `compute`)."""
        if self._compiled is None:
            self._compiled = compile_model(self.path, self.component, "run")
        return self._compiled.module

    @property
    def warnings(self):
        return self.module and self._compiled.warnings

    @property
    def parameters(self) -> dict[str, float]:
        """Every parameter's default value."""
        return self.module.parameters({}) if not self.module.REQUIRED else {}

    def run(self, values: dict[str, float] | None = None, **more: float) -> Results:
        """Simulate as the `simulate` block says; `values` (or keywords) override parameters."""
        given = {**(values or {}), **more}
        _check_sets(self.module, given)
        return simulate(self.module, given)

    def compute(self, goal: str | None = None, values: dict[str, float] | None = None,
                **more: float) -> dict[str, float]:
        """Solve a goal ("a, b -> c", or the component's only goal) for the given values."""
        compiled = compile_model(self.path, self.component, "compute", goal)
        model = compiled.module
        given = {**(values or {}), **more}
        _check_sets(model, given, model.GOAL_INPUTS)
        return evaluate_goal(model, given)


    # ---- analyses (see runtime/analysis and docs/analysis.md) ---------------------------

    def bench(self, inputs=(), outputs=None):
        """The test bench's module of the analyses: the component driven through `inputs`
        (and whatever it leaves undetermined), recording `outputs`."""
        from .build import compile_bench

        return compile_bench(self.path, self.component, list(inputs),
                             list(outputs) if outputs is not None else None).module

    def linearize(self, inputs=(), outputs=None, at: dict | None = None,
                  time: float | None = None):
        """A, B, C, D at the steady state with `at` (parameters and inputs), or at `time` of
        a run of the model as written."""
        from ..runtime.analysis import linearize
        from .analyze import check_at

        bench = self.bench(inputs, outputs)
        return linearize(bench, check_at(bench, dict(at or {})), time)

    def freqresp(self, input: str, output: str, frequencies=None, amplitude: float | None = None,
                 at: dict | None = None):
        """The frequency response of `output` to `input` at `frequencies` (Hz; default: a
        decade beyond the modes on either side), from the linear model, or by simulation with
        a sine of `amplitude`."""
        import numpy as np

        from ..runtime import analysis
        from .analyze import check_at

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
        from ..runtime.analysis import steady_sweep
        from .analyze import check_at

        bench = self.bench([], record)
        if name not in bench.SETTABLE and name not in bench.INPUTS:
            bench = self.bench([name], record)
        at = check_at(bench, dict(at or {}))
        check_at(bench, {name: 0.0})
        return steady_sweep(bench, at, name, values, list(record or bench.OUTPUTS))

    def fit(self, data, parameters: dict, fixed: dict | None = None):
        """Least squares of the recorded variables against `data` (a CSV's path, or a dict
        with "time" and columns named as a run writes them). `parameters`: name -> start, or
        (start, low, high)."""
        import numpy as np

        from ..runtime.fitting import Parameter, fit
        from .analyze import read_data

        if isinstance(data, dict):
            times = np.asarray(data["time"], dtype=float)
            columns = {k: np.asarray(v, dtype=float) for k, v in data.items() if k != "time"}
        else:
            times, columns = read_data(str(data))
        chosen = [Parameter(n, *(v if isinstance(v, (tuple, list)) else (v,)))
                  for n, v in parameters.items()]
        fixed = dict(fixed or {})
        _check_sets(self.module, {**fixed, **{p.name: p.start for p in chosen}})
        return fit(self.module, times, columns, chosen, fixed)


def load(path: str, component: str | None = None) -> Model:
    return Model(path, component)
