"""The emit stage, its data in and out: a Plan in, a model module out, which holds what
runtime/model_api.py declares (its constants, functions and `evaluate` modes) and computes the
model's equations."""

from __future__ import annotations

import os
import subprocess
import sys


import pytest

from conftest import ROOT, SPECS
from polesynth.compiler.front.resolve import load_program
from polesynth.compiler.pipeline import DYNAMICS, choose_problem, generate, generate_bench
from polesynth.runtime import model_api

DECAY = SPECS / "examples" / "decay.spec"

GOAL = """
component Divider {
    param R1 = 1;
    param R2 = 3;
    var u, v, i;
    u = (R1 + R2)*i;
    v = R2*i;
    goal u -> v;
}
"""


def module_of(path, build=generate, *args):
    program, _ = load_program(str(path))
    ctype = program.component(None)
    source, _, _ = build(program, ctype, *args)
    name = f"{path}.py"
    return model_api.load(model_api.compile_source(source, name), "m", name, source), source


def test_a_module_of_the_dynamics_holds_the_interface():
    model, _ = module_of(DECAY, generate, DYNAMICS)
    assert set(model_api.SIMULATION) <= set(vars(model))
    assert not model_api.is_goal(model) and not model_api.is_bench(model)
    assert not model_api.has_events(model) and not model_api.calls_hosts(model)
    assert model.STATES == ["x"] and model.RECORD == ["x", "der(x)"]


def test_evaluate_computes_the_equations_in_each_mode():
    model, _ = module_of(DECAY, generate, DYNAMICS)
    p = model.parameters({"tau": 0.5})
    evaluate = model.bind(p)
    assert model.initial_state(p) == [2.0]
    assert evaluate(0.0, [2.0]) == [pytest.approx(-4.0)]  # der(x) = -x/tau
    derivatives, recorded = evaluate(0.0, [1.0], "record")
    assert derivatives == [pytest.approx(-2.0)] and list(recorded) == pytest.approx([1.0, -2.0])
    assert evaluate(0.0, [1.0], "jacobian") == {(0, 0): pytest.approx(-2.0)}  # by (row, column)


def test_a_goal_module_holds_the_goal_interface(write):
    path = write("divider.spec", GOAL)
    program, _ = load_program(str(path))
    ctype = program.component(None)
    model, _ = module_of(path, generate, choose_problem(program, ctype, None))
    assert model_api.is_goal(model) and set(model_api.GOAL) <= set(vars(model))
    assert model.GOAL_INPUTS == ["u"] and model.GOAL_OUTPUTS == ["v"]
    assert model.bind(model.parameters({}))(0.0, {"u": 8.0})["v"] == pytest.approx(6.0)


def test_a_bench_module_adds_the_bench_interface(write):
    model, _ = module_of(DECAY, generate_bench, [], ["x"])
    assert model_api.is_bench(model) and set(model_api.BENCH) <= set(vars(model))
    assert model.OUTPUTS == ["x"]


def test_the_module_is_the_same_text_every_time():
    assert module_of(DECAY, generate, DYNAMICS)[1] == module_of(DECAY, generate, DYNAMICS)[1]


def test_a_module_without_the_interface_is_refused_by_name():
    code = [compile("COMPONENT = 'A'\ndef bind(p):\n    return None\n", "a.py", "exec")]
    with pytest.raises(model_api.InterfaceError, match="it has no .*STATES"):
        model_api.load(code, "a", "a.py", "")


@pytest.mark.parametrize("spec", ["tests/specs/msl/SwitchWithArc.spec",
                                  "tests/specs/msl/SlewRateLimiter.spec",
                                  "specs/servovalve/drive_step.spec"])
def test_the_module_does_not_depend_on_the_hash_seed(spec):
    # the crossings of the `if`s came out in the order of a set of sympy terms
    texts = {subprocess.run([sys.executable, "-m", "polesynth.cli", "compile", str(ROOT / spec)],
                            capture_output=True, text=True, check=True,
                            env={**os.environ, "PYTHONHASHSEED": seed}).stdout
             for seed in ("1", "2", "3")}
    assert len(texts) == 1
