"""The Python API, for notebooks and scripts:

    from polesynth.compiler.api import load
    model = load("specs/servovalve/fig4_step.spec")
    results = model.run({"Uamp": 4})          # Results: results["sv.z"] is (time, members)
    model.compute("u_in, u_out -> i", u_in=10, u_out=2)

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


def load(path: str, component: str | None = None) -> Model:
    return Model(path, component)
