"""The passes in order, the one place that calls them: the resolved program is flattened and its
index reduced (reduced_system), a problem planned (plan_problem), and the plan emitted as a
model module (generate, generate_bench). build.py imports this module only where it builds: a
run from the cache needs none of the passes, and importing sympy alone takes longer than loading
a cached model."""

from __future__ import annotations

import os
from dataclasses import replace

from .diagnostics import Diagnostic, SpecError, did_you_mean, error
from .emit.emit import emit_module
from .flat.arrays import NotArrayForm, array_of
from .flat.elaborate import root_variant
from .flat.flatten import System, flatten
from .flat.spec_text import expr_text
from .flat.symbolic import read_table
from .front import syntax as ast
from .front.resolve import ComponentType, Program
from .plan.balance import Balance, balance
from .plan.goals import DYNAMICS, Problem, goal_problem, parse_goal
from .plan.opening import drive_inputs, open_inputs, source_variable
from .plan.array_plan import plan_with_arrays
from .plan.planner import plan_dynamics, plan_goal
from .plan.start import start_equations, start_problem
from .structure.index_reduction import reduce_index


def plan_problem(system, problem: Problem, record: list[str] | None = None, wanted=()):
    """The plan of a goal, or of the dynamics with `record` (default: the `simulate` block's)
    and the variables `wanted` at every evaluation besides."""
    if problem.is_goal:
        if system.array_equations:
            raise NotArrayForm("a goal computes its variables one by one")
        return plan_goal(system, problem.inputs, problem.outputs, problem.text, problem.span)
    if record is None:
        record = system.recorded()
    wanted = set(wanted) | {n for eq in start_equations(system) for n in eq.variables}
    wanted |= system.event_reads()  # computed at every event check
    wanted |= system.delay_reads()  # the history evaluates them at past instants
    if system.array_equations:
        return plan_with_arrays(system, record, sorted(wanted))
    return plan_dynamics(system, record, sorted(wanted))


def generate(program: Program, ctype: ComponentType, problem: Problem,
             record: list[str] | None = None, drives: dict | None = None,
             keep_arrays: bool = True):
    """(source of the module, plan, system); `record` replaces the `simulate` block's list,
    `drives` (name -> (table file, column): `--input`) drive variables from time tables.
    Large regular `for` nests stay array equations where the model allows (`keep_arrays`);
    where it does not, it is unrolled, and the plan says why."""
    if keep_arrays:
        try:
            return _generate(program, ctype, problem, record, drives, True)
        except NotArrayForm as why:
            source, plan, system = _generate(program, ctype, problem, record, drives, False)
            plan.warnings.append(Diagnostic(
                "note", f"the arrays are unrolled, one equation an element: {why}", None))
            return source, plan, system
    return _generate(program, ctype, problem, record, drives, False)


def _generate(program, ctype, problem, record, drives, keep_arrays: bool):
    # goals too are planned after index reduction: a goal sees the states its dynamics keep
    if drives:
        flat = flatten(program, ctype, keep_arrays=keep_arrays)
        tables = {n: (lambda n=n, table=table: driving_table(n, *table))
                  for n, table in drives.items()}
        system = _reduced(drive_inputs(flat, tables))
    else:
        system = reduced_system(program, ctype, keep_arrays=keep_arrays)
    if problem.is_goal:
        record = []
    elif record is None:
        record = system.recorded()
    else:
        record = recorded_names(system, record)
    plan = plan_problem(system, problem, record)
    if problem.is_goal:
        _refuse_delays(plan)
    start = None if problem.is_goal else start_problem(system, plan, start_equations(system))
    # a goal's states start where the dynamics' start problem puts them
    start_from_dynamics = problem.is_goal and bool(start_equations(system))
    source = emit_module(system, plan, record, system.simulate,
                         problem.outputs if problem.is_goal else None, problem.inputs, start,
                         start_from_dynamics)
    return source, plan, system


def _refuse_delays(plan) -> None:
    """A goal is one instant, which has no past for `delay` to read."""
    for step in plan.steps:
        equations = [step.equation] if hasattr(step, "equation") else getattr(
            step, "equations", [])
        for eq in equations:
            if eq.template.has_delay:
                raise error("a goal computes one instant, and this equation reads the past "
                            "(`delay`): simulate it with `polesynth run`", eq.span)


def driving_table(name: str, file: str, column: str):
    """(times, values, None) of the table `--input` drives `name` by, read as `table()` reads
    one."""
    call = ast.Call("table", (None, ast.StringLit(file, None), ast.StringLit(column, None)), None)
    try:
        times, values = read_table(os.path.dirname(file), call)
    except SpecError as exc:
        first, *rest = exc.diagnostics
        raise SpecError([replace(first, message=f"--input {name}: {first.message}"),
                         *rest]) from None
    return times, values, None


def recorded_names(system, names: list[str]) -> list[str]:
    """Names to record as a user gives them (`--record`): variables, der(x), whole arrays (as
    their elements); an unknown one is an error that suggests the nearest."""
    out = []
    for name in names:
        found = array_of(name, system.arrays)  # an element of an array kept whole
        if name in system.index or found is not None and not found.info.param:
            out.append(name)
            continue
        whole = system.arrays.get(name)
        if whole is not None and not whole.param:
            out.extend(whole.element(k) for k in range(whole.size))
            continue
        elements = [v.name for v in system.variables if v.name.startswith(name + "[")
                    and v.name[len(name):].count("[") == 1 and v.name.endswith("]")]
        if not elements:
            raise error(f"--record {name}: no variable named `{name}` in `{system.root.name}`"
                        + did_you_mean(name, [v.name for v in system.variables]))
        out.extend(elements)
    return list(dict.fromkeys(out))


def generate_bench(program: Program, ctype: ComponentType, inputs: list[str],
                   outputs: list[str] | None):
    """(source of the test bench's module, plan, system): the component driven through its
    inputs (see opening), recording the outputs, the inputs and the states."""
    opened = open_inputs(flatten(program, ctype, keep_arrays=False), inputs, outputs)
    system = reduce_index(opened.system)
    if system.delays:
        node, span = system.delays[0]
        raise error(f"the analyses take the model at an operating point, and `{expr_text(node)}` "
                    "reads the past: a delay-differential equation has no finite linear model "
                    "(A, B, C, D) nor a steady state found this way; simulate it with "
                    "`polesynth run` (a family of runs for a parameter's effect)", span)
    sources = [source_variable(n) for n in opened.sources]
    record = list(dict.fromkeys(opened.outputs + opened.inputs + list(system.states) + sources))
    plan = plan_problem(system, DYNAMICS, record)
    start = start_problem(system, plan, start_equations(system))
    source = emit_module(system, plan, record, system.simulate, None, [], start, False, opened)
    return source, plan, system


def reduced_system(program: Program, ctype: ComponentType, import_hosts: bool = True,
                   keep_arrays: bool = True):
    """The flat system of a component with its index reduced: what every plan is made from.
    `import_hosts=False` for the commands that must not run a host module (check, plan)."""
    return _reduced(flatten(program, ctype, import_hosts=import_hosts, keep_arrays=keep_arrays))


def planned_system(program: Program, ctype: ComponentType, problem: Problem,
                   import_hosts: bool = True, keep_arrays: bool = True):
    """(the system, its plan of `problem`) for the commands that show a plan: with its arrays
    kept whole where the model allows, else unrolled, the plan saying why."""
    system = reduced_system(program, ctype, import_hosts, keep_arrays)
    try:
        return system, plan_problem(system, problem)
    except NotArrayForm as why:
        system = reduced_system(program, ctype, import_hosts, keep_arrays=False)
        plan = plan_problem(system, problem)
        plan.warnings.append(Diagnostic(
            "note", f"the arrays are unrolled, one equation an element: {why}", None))
        return system, plan


def _reduced(system: System) -> System:
    """Index reduction sees the elements one by one: a system with array equations is planned
    as it is, and unrolled where its plan needs more (NotArrayForm)."""
    return system if system.array_equations else reduce_index(system)


def checked_system(program: Program, ctype: ComponentType):
    """The flat system of a component, checked as far as `check` goes: sizes, indices and
    connections need the component unrolled, and where it simulates, its start problem the plan
    of the dynamics. Runs no host module."""
    # unrolled: the balance and the start problem count the equations and unknowns one by one
    system = flatten(program, ctype, import_hosts=False, keep_arrays=False)
    if ctype.simulate is not None:
        reduced = reduce_index(system)
        start = start_equations(reduced)
        if start:
            start_problem(reduced, plan_problem(reduced, DYNAMICS), start)
    return system


def checked_balance(program: Program, ctype: ComponentType) -> tuple[System, Balance]:
    """The system of `checked_system` and its balance: the equations and unknowns of the
    component as written, and which unknowns are open and which equations extra."""
    system = checked_system(program, ctype)
    return system, balance(system)


def check_findings(system: System, found: Balance) -> list[Diagnostic]:
    """What `check` says of a system that checks out, besides its balance line: a warning for
    each parameter without a value, the balance's report (a note), a note at each flow pole
    connected to nothing."""
    findings = [
        Diagnostic(
            "warning",
            f"parameter `{p.name}` has no default and no value; give it one "
            f"(where it is instantiated, or `--set {p.name}=...`) before a run",
            p.span,
            (("the instance gives it none", p.instance),) if p.instance else (),
        )
        for p in system.params.values() if p.value is None
    ]
    report = found.report()
    if report is not None:
        findings.append(report)
    findings += [Diagnostic("note", f"flow pole `{name}` is connected to nothing: its flows "
                            "are 0", span) for name, span in system.unconnected]
    return findings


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
