"""The flat stage, its data in and out: a resolved Program in, a System out (its variables, its
equations with their variables, its states, its connection sets, its parameters)."""

from __future__ import annotations

import shutil

import pytest

from conftest import SPECS
from polesynth.compiler.flat.flatten import flatten
from polesynth.compiler.flat.spec_text import expr_text
from polesynth.compiler.front.resolve import load_program

CIRCUIT = """
import "pins.spec";
component RC {
    param U = 2 [V];
    VoltageSource src(U = U);
    Resistor r(R = 10);
    Capacitor c(C = 1e-3);
    Ground g;
    connect(src.p, r.p);
    connect(r.n, c.p);
    connect(c.n, src.n, g.p);
    simulate { stop = 0.1; }
}
"""


@pytest.fixture
def pins(tmp_path):
    """specs/examples/pins.spec beside the specs a test writes."""
    shutil.copy(SPECS / "examples" / "pins.spec", tmp_path / "pins.spec")


def system_of(write, text, component=None):
    path = write("model.spec", text)
    program, _ = load_program(str(path))
    return flatten(program, program.component(component))


def test_the_system_holds_every_instance_variable_by_its_qualified_name(write, pins):
    system = system_of(write, CIRCUIT)
    names = {v.name for v in system.variables}
    assert {"src.v_p", "r.i", "r.i_n", "c.v", "der(c.v)", "g.v"} <= names
    assert all(system.index[v.name] == k for k, v in enumerate(system.variables))
    assert system.states == ["c.v"]


def test_each_equation_lists_the_variables_it_relates(write, pins):
    system = system_of(write, CIRCUIT)
    for eq in system.equations:
        free = {str(s) for s in eq.residual().free_symbols}
        named = {system.variables[v].name for v in eq.variables}
        assert named and named == {n for n in free if n in system.index}, eq


def test_a_connection_set_gives_equal_potentials_and_a_flow_balance(write, pins):
    system = system_of(write, CIRCUIT)
    # three poles in one set: two potential equalities and one sum of flows
    residuals = [str(eq.residual()) for eq in system.equations]
    assert any("c.v_n" in r and "src.v_n" in r for r in residuals)
    assert any("c.i_n" in r and "src.i_n" in r and "g.i" in r for r in residuals)


def test_the_system_is_square_where_the_component_is_balanced(write, pins):
    system = system_of(write, CIRCUIT)
    unknowns = len(system.variables) - len(system.states)  # the states are known to the plan
    assert len(system.equations) == unknowns


def test_a_modifier_reaches_the_instance_parameter(write, pins):
    system = system_of(write, CIRCUIT)
    assert "r.R" in system.params and "c.C" in system.params
    assert str(system.params["src.U"].value) == "U"


def test_equalities_read_as_the_spec_writes_them(write):
    # the plan, the event log and the messages show `a == b` and `a != b`, not sympy's Eq/Ne
    system = system_of(write, """
    component Modes {
        discrete Integer mode;
        discrete Boolean moving;
        var v;
        der(v) = 1;
        moving = pre(mode) == 1 or v != 0;
        when moving { mode := 1; }
    }
    """)
    (equation,) = system.discrete_equations
    assert expr_text(equation.value) in ("pre(mode) == 1 or v != 0", "v != 0 or pre(mode) == 1")
