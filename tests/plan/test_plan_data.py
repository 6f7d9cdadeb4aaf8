"""The plan stage, its data in and out: a System in, a Plan out (its steps in an order where
each reads only what is known, every target computed exactly once, loops as blocks with their
tears), and the event facts the plan finds (crossings, time events)."""

from __future__ import annotations


from polesynth.compiler.front.resolve import load_program
from polesynth.compiler.pipeline import DYNAMICS, plan_problem, reduced_system
from polesynth.compiler.plan.events import equation_crossings, time_root
from polesynth.compiler.plan.planner import step_inputs
from polesynth.compiler.plan.steps import Assign, Block, outputs_of

LOOP = """
component Loop {
    param k = 2;
    var x, a, b;
    init x = 1;
    a + b = x;
    a - k*b = 0;
    der(x) = -a;
    simulate { stop = 1; record = (a, b); }
}
"""

SWITCHED = """
component Switched {
    param t1 = 0.5;
    var x, u, y;
    init x = 0;
    u = if time > t1 then 1 else 0;
    y = if x > 0.2 then 1 else 0;
    der(x) = u + y;
    simulate { stop = 1; record = (u, y); }
}
"""


def planned(write, text):
    program, _ = load_program(str(write("model.spec", text)))
    system = reduced_system(program, program.component(None))
    return system, plan_problem(system, DYNAMICS)


def test_each_step_reads_only_what_is_known_before_it(write):
    system, plan = planned(write, LOOP)
    known = {system.index[n] for n in plan.inputs if n in system.index}
    for step in plan.steps:
        assert set(step_inputs(step, system)) <= known, step
        known |= {system.index[n] for n in outputs_of(step)}


def test_every_target_is_computed_exactly_once(write):
    _, plan = planned(write, LOOP)
    computed = plan.computed()
    assert len(computed) == len(set(computed))
    assert {"der(x)", "a", "b"} <= set(computed)


def test_simultaneous_equations_become_a_block_with_its_tears(write):
    _, plan = planned(write, LOOP)
    blocks = [s for s in plan.steps if isinstance(s, Block)]
    assert len(blocks) == 1
    block = blocks[0]
    assert set(block.unknowns) == {"a", "b"} and len(block.tears) == 1
    assert block.tears[0] in block.unknowns
    assert all(isinstance(s, Assign) for s in block.steps)
    assert len(block.residuals) == len(block.tears)


def test_the_plan_finds_the_crossings_and_which_of_them_are_time_events(write):
    system, plan = planned(write, SWITCHED)
    crossings = {str(g): g for g, _, _ in equation_crossings(plan, system)}
    assert set(crossings) == {"t1 - time", "x - 0.2"}
    assert str(time_root(crossings["t1 - time"], system)) == "t1"
    assert time_root(crossings["x - 0.2"], system) is None
