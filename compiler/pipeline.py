"""The passes in order, the one place that calls them: the resolved program is flattened and its
index reduced (reduced_system), a problem planned (plan_problem), and the plan emitted as a
model module (generate, generate_bench). build.py imports this module only where it builds: a
run from the cache needs none of the passes, and importing sympy alone takes longer than loading
a cached model."""

from __future__ import annotations

from .diagnostics import error
from .emit.emit import emit_module
from .flat.elaborate import root_variant
from .flat.flatten import flatten
from .front.resolve import ComponentType, Program
from .plan.goals import DYNAMICS, Problem, goal_problem, parse_goal
from .plan.opening import open_inputs, source_variable
from .plan.planner import plan_dynamics, plan_goal
from .plan.start import start_equations, start_problem
from .structure.index_reduction import reduce_index


def plan_problem(system, problem: Problem, record: list[str] | None = None, wanted=()):
    """The plan of a goal, or of the dynamics with `record` (default: the `simulate` block's)
    and the variables `wanted` at every evaluation besides."""
    if problem.is_goal:
        return plan_goal(system, problem.inputs, problem.outputs, problem.text, problem.span)
    if record is None:
        record = system.recorded()
    wanted = set(wanted) | {n for eq in start_equations(system) for n in eq.variables}
    for w in system.whens:  # what the `when`s read must be computed at every event check
        for expr in [w.cond] + [v for kind, _, v, _ in w.actions if kind != "terminate"]:
            if expr is not None:
                wanted |= {s.name for s in expr.free_symbols if s.name in system.index}
    return plan_dynamics(system, record, sorted(wanted))


def generate(program: Program, ctype: ComponentType, problem: Problem):
    """(source of the module, plan, system)."""
    # goals too are planned after index reduction: a goal sees the states its dynamics keep
    system = reduced_system(program, ctype)
    plan = plan_problem(system, problem)
    record = system.recorded() if not problem.is_goal else []
    start = None if problem.is_goal else start_problem(system, plan, start_equations(system))
    # a goal's states start where the dynamics' start problem puts them
    start_from_dynamics = problem.is_goal and bool(start_equations(system))
    source = emit_module(system, plan, record, system.simulate,
                         problem.outputs if problem.is_goal else None, problem.inputs, start,
                         start_from_dynamics)
    return source, plan, system


def generate_bench(program: Program, ctype: ComponentType, inputs: list[str],
                   outputs: list[str] | None):
    """(source of the test bench's module, plan, system): the component driven through its
    inputs (see opening), recording the outputs, the inputs and the states."""
    opened = open_inputs(flatten(program, ctype), inputs, outputs)
    system = reduce_index(opened.system)
    sources = [source_variable(n) for n in opened.sources]
    record = list(dict.fromkeys(opened.outputs + opened.inputs + list(system.states) + sources))
    plan = plan_problem(system, DYNAMICS, record)
    start = start_problem(system, plan, start_equations(system))
    source = emit_module(system, plan, record, system.simulate, None, [], start, False, opened)
    return source, plan, system


def reduced_system(program: Program, ctype: ComponentType, import_hosts: bool = True):
    """The flat system of a component with its index reduced: what every plan is made from.
    `import_hosts=False` for the commands that must not run a host module (check, plan)."""
    return reduce_index(flatten(program, ctype, import_hosts=import_hosts))


def checked_system(program: Program, ctype: ComponentType):
    """The flat system of a component, checked as far as `check` goes: sizes, indices and
    connections need the component unrolled, and where it simulates, its start problem the plan
    of the dynamics. Runs no host module."""
    system = flatten(program, ctype, import_hosts=False)
    if ctype.simulate is not None:
        reduced = reduce_index(system)
        start = start_equations(reduced)
        if start:
            start_problem(reduced, plan_problem(reduced, DYNAMICS), start)
    return system


def choose_problem(program: Program, ctype: ComponentType, goal: str | None) -> Problem:
    """The goal given on the command line, else the component's only `goal`."""
    if goal is not None:
        return parse_goal(program, ctype, goal)
    if len(ctype.goals) == 1:
        return goal_problem(root_variant(program, ctype).goals[0])
    if not ctype.goals:
        raise error(f"component `{ctype.name}` has no `goal`; give one with --goal \"a, b -> c\"",
                    ctype.decl.span)
    raise error(f"component `{ctype.name}` has {len(ctype.goals)} goals; choose one with --goal",
                ctype.decl.span,
                notes=[(f"a goal: --goal \"{goal_problem(g).text}\"", g.span) for g in ctype.goals])
