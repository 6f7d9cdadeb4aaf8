"""The emitter's entry: a plan becomes a standalone Python module (model.py.j2).

The generated code reads like a careful person wrote it: one line a step, names from the spec,
each line with the place it came from. emit_module fills the template with what the other
modules of this folder write: the steps (lower), the derivatives (derivatives), the events
(event_code); what only the module's frame needs (parameters, settings, sweeps, record) is
here.
"""

from __future__ import annotations

import re
from pathlib import Path

import jinja2
import sympy as sp

from .. import __version__
from ..flat.arrays import NotArrayForm
from ..flat.flatten import FlatEquation, System, event_exprs, parameter_order
from ..flat.spec_text import expr_text
from ..flat.symbolic import ToSympy
from ..front import syntax as ast
from ..plan.events import interp_points
from ..plan.steps import Assign, Block, Call, Plan, outputs_of
from .derivatives import jacobian_body, linear_body, start_body
from .emitter import Emitter
from .event_code import round_code, source_corners, time_events, when_code
from .lines import Lines, comment_of, comment_text, place_of
from .lower import equation_names, names_read, write_steps

_TEMPLATES = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(__file__).parent),
    keep_trailing_newline=True,
    trim_blocks=True,
    lstrip_blocks=True,
    undefined=jinja2.StrictUndefined,
)
_TEMPLATES.filters["py"] = repr
_TEMPLATES.filters["comment_text"] = comment_text


def _used_in(pairs, text: str):
    """The (name, identifier) pairs whose identifier occurs in `text`, some generated code."""
    found = set(re.findall(r"[A-Za-z_]\w*", text))
    return [(name, ident) for name, ident in pairs if ident in found]


_TEMPLATES.filters["used_in"] = _used_in


def emit_module(system: System, plan: Plan, record: list[str] | None = None,
                simulate: ast.Simulate | None = None, goal_outputs: list[str] | None = None,
                goal_inputs: list[str] = (), start=None, start_from_dynamics: bool = False,
                bench=None) -> str:
    """The source of a standalone module for `plan` (dynamics, or a goal if goal_outputs, with
    the inputs the goal names; a test bench's with `bench`, an opening.Opened)."""
    e = Emitter(system, plan, keep=_subtask_names(plan))
    if goal_outputs is not None:  # computed once: one function, every step in it
        static, dynamic = Lines(1), Lines(1)
        write_steps(e, plan.steps, dynamic, in_time=True)
    else:
        static_steps = [s for s in plan.steps if s.static]
        dynamic_steps = [s for s in plan.steps if not s.static]
        static = Lines(1)
        write_steps(e, static_steps, static, in_time=False)
        dynamic = Lines(1)
        if e.arrays is not None:
            e.arrays.prologue(dynamic, [n for s in static_steps for n in outputs_of(s)])
        write_steps(e, dynamic_steps, dynamic, in_time=True)
    jacobian_code = start_code = linear_code = None
    # the derivatives' code may be ten times the model's own before differences are cheaper
    budget = 10 * (len(dynamic.lines) + sum(f.count("\n") for f in e.functions)) + 1000
    if e.arrays is not None and start is not None and start.equations:
        raise NotArrayForm("the start problem sees the states one by one")
    if goal_outputs is None and system.states and e.arrays is None:
        jacobian_code = jacobian_body(e, dynamic_steps, list(system.states), budget)
    if goal_outputs is None and start is not None and start.equations:
        # without states too: an `init` of a variable the equations fix is checked there
        start_code = start_body(e, dynamic_steps, list(system.states), start, budget)
    if bench is not None:  # a static model's too: its outputs by its inputs
        linear_code = linear_body(e, dynamic_steps, list(system.states), bench.inputs,
                                  bench.outputs, budget)
    used_params = sorted(system.params)
    record = list(record or [])
    record_codes = [e.ident(r) if r in system.index or e.arrays is None
                    else e.arrays.element_code(r) for r in record]
    for eq in plan.leftovers:  # their residuals and scales come after the recorded values
        record_codes.append(e.residual_code(eq))
        record_codes.append(e.scale_code(eq))
    crossings, conditions, action_values, when_rows, sample_rows, owners, roots = \
        when_code(e, system, plan) if goal_outputs is None else ([], [], [], [], [], [], [])
    rounds = round_code(e, system) if goal_outputs is None else None
    evaluate_env = [] if goal_outputs is not None else _evaluate_env(
        e, dynamic_steps, record, start.equations if start_code is not None else (),
        bench.outputs if linear_code is not None else ())
    states = list(system.states)
    init_values = []
    for s in states:
        init = system.inits.get(s)
        fixed = init is not None and not any(v.name in system.index for v in init[0].free_symbols)
        init_values.append(e.code(init[0]) if fixed else "0.0")
    blocks = list(_all_blocks(plan.steps))
    settings, sweeps = _simulate_code(system, simulate, e)
    units = {v.name: v.unit for v in system.variables if v.unit}
    units.update({p.name: p.unit for p in system.params.values() if p.unit})
    docs = {v.name: v.doc for v in system.variables if v.doc}
    docs.update({p.name: p.doc for p in system.params.values() if p.doc})
    for a in system.arrays.values():  # kept whole: named once, for all its elements
        if a.unit:
            units[a.name] = a.unit
            if a.state:
                units[f"der({a.name})"] = f"({a.unit})/s"
        if a.doc:
            docs[a.name] = a.doc
    if goal_outputs is not None:  # a state the goal names is an input too, not only its init
        goal_inputs = [n for n in plan.inputs if n not in states or n in goal_inputs]
    else:
        goal_inputs = []
    return _TEMPLATES.get_template("model.py.j2").render(
        version=__version__,
        component=system.root.name,
        title=plot_title(system.root.decl.doc),
        spec=system.root.file,
        problem=plan.problem,
        is_goal=goal_outputs is not None,
        goal_inputs=[(n, e.ident(n)) for n in goal_inputs],
        goal_outputs=[(n, e.ident(n)) for n in (goal_outputs or []) if n in system.index],
        goal_output_names=list(goal_outputs or []),
        parameters=parameter_lines(e),
        settable=[n for n in system.params if system.params[n].kind == "param"],
        constants=[n for n in system.params if system.params[n].kind == "const"],
        derived=[n for n, p in system.params.items()
                 if p.value is not None and p.value.free_symbols],
        required={n: (place_of(p.span), place_of(p.instance))
                  for n, p in system.params.items() if p.value is None},
        param_idents=[(n, e.ident(n)) for n in used_params],
        parameter_places=[(e.ident(n), place_of(e.system.params[n].span)) for n in used_params],
        states=[(s, e.ident(s)) for s in states],
        state_names=repr(states) if e.arrays is None else e.arrays.state_names(states),
        unpack=_unpack(e, states),
        discrete=[k for k, s in enumerate(states) if s in system.discrete],
        derivatives=[e.ident(f"der({s})") for s in states],
        derivatives_code=e.arrays.derivatives([e.ident(f"der({s})") for s in states])
        if e.arrays is not None else "[" + ", ".join(e.ident(f"der({s})") for s in states) + "]",
        init_values=init_values,
        initial_code=e.arrays.initial_state(init_values) if e.arrays is not None
        else "[" + ", ".join(init_values) + "]",
        array_boxes=e.arrays.boxes if e.arrays is not None else [],
        gathered=e.arrays.gathered() if e.arrays is not None else [],
        record=list(zip(record, record_codes[:len(record)])),
        record_codes=record_codes,
        leftovers=[(_leftover_text(eq), place_of(eq.span)) for eq in plan.leftovers],
        static_code=static.text(),
        dynamic_code=dynamic.text(),
        blocks=[(b.number, start_values(e, b)) for b in blocks],
        block_infos=e.blocks,
        hosts=[(ident, module, func, directory) for (module, func, directory), ident in
               e.hosts.items()],
        settings=settings,
        sweeps=sweeps,
        corners=source_corners(plan, system, e) + time_events(roots, e)
        if goal_outputs is None else [],
        units=units,
        types={n: system.types[n] for n in sorted(system.types)},
        docs=docs,
        arrays=dict(sorted(system.array_sizes.items())),
        names=[(v.name, e.names[v.name]) for v in system.variables],
        places=list(e.places.items()),
        functions=e.functions,
        evaluate_env=evaluate_env,
        jacobian_code=jacobian_code,
        start_code=start_code,
        linear_code=linear_code,
        bench=bench,
        bench_sources=[(name, _source_text(name, eq), place_of(eq.span))
                       for name, eq in bench.sources.items()] if bench is not None else [],
        time_places=sorted({place_of(st.span) for st in plan.steps if isinstance(st, Assign)
                            and not st.static and st.equation.template.uses_time
                            and not st.equation.origin.startswith("the bench's")
                            and not st.target.startswith("source(")}),
        start_from_dynamics=start_from_dynamics,
        crossings=crossings,
        conditions=conditions,
        action_values=action_values,
        when_rows=when_rows,
        sample_rows=sample_rows,
        rounds=rounds,
        owners=owners,
        timed=[k for k, root in enumerate(roots) if root is not None],
        points=interp_points(plan),
        delays=[(e.code(node.args[0]), e.code(node.args[1]), expr_text(node), place_of(span))
                for node, span in system.delays],
        start_free=[states.index(n) for n in start.free] if start is not None else [],
        start_rows=list(start.rows) if start is not None else [],
        start_equations=[(eq.text, place_of(eq.span)) for eq in start.equations]
        if start is not None else [],
    )


def _unpack(e: Emitter, states: list[str]) -> str:
    """evaluate's first line: the states' identifiers from x (the scalar states' part of it,
    where arrays follow them)."""
    if not states:
        return ""
    names = ", ".join(e.ident(s) for s in states) + ("," if len(states) == 1 else "")
    return f"{names} = x" if e.arrays is None else f"{names} = x[:{len(states)}]"


def _evaluate_env(e: Emitter, dynamic_steps, record: list[str], start_equations,
                  bench_outputs) -> list[str]:
    """What evaluate takes from bind, which computed it once: the parameters, the blocks'
    start values and the static steps' results that evaluate's code reads. What it reads is
    the plan's, not found in the printed code: what the dynamic steps read, the derivatives,
    the recorded values, the leftovers, the start equations, a bench's outputs, the `when`s."""
    system, plan = e.system, e.plan
    reads = set().union(*(names_read(e, step) for step in dynamic_steps))
    reads |= {f"der({s})" for s in system.states} | set(record) | set(bench_outputs)
    for eq in plan.leftovers:
        reads |= equation_names(eq)
    for eq in start_equations:
        reads |= {s.name for s in eq.residual.free_symbols}
    for expr in event_exprs(system.whens, system.discrete_equations):
        reads |= {s.name for s in expr.free_symbols}
    for node, _ in system.delays:  # the history evaluates them
        reads |= {s.name for s in node.free_symbols}
    if e.arrays is not None:  # elements computed once, stored into their arrays
        reads |= {n for step in plan.steps if step.static for n in outputs_of(step)
                  if e.arrays.element_code(n) is not None}
    computed_once = set(system.params) | {n for step in plan.steps if step.static
                                          for n in outputs_of(step)}
    once = {e.ident(n) for n in computed_once}
    # a name read that bind computed is one of those, or an alias of one
    read = {e.ident(n) for n in reads if n in computed_once or n in e.aliases}
    starts = {f"START_{b.number}" for b in _all_blocks(dynamic_steps)}
    gathered = [ident for ident, _, _ in e.arrays.gathered()] if e.arrays is not None else []
    return sorted((read & once) | starts) + gathered + (["delays"] if system.delays else [])


def parameter_lines(e: Emitter) -> list[tuple[str, str]]:
    """The lines of the generated `parameters(given)`, each with its comment: a given value,
    else the default, in an order where each comes after those its value uses."""
    out = []
    printed: dict[sp.Expr, str] = {}  # defaults are of parameters only: no alias in them
    for name in parameter_order(e.system.params):
        p = e.system.params[name]
        ident = e.ident(name)
        if p.value is None:
            default = f"rt.missing({name!r}, {place_of(p.span)})"
        else:
            if p.value not in printed:
                printed[p.value] = e.code(p.value)
            default = printed[p.value]
        if p.kind == "const":
            line = f"{ident} = {default}"
        else:
            line = f"{ident} = given[{name!r}] if {name!r} in given else {default}"
        out.append((line, comment_of(p.span)))
    return out


def start_values(e: Emitter, block: Block) -> str:
    """The code of a block's START_n: where its Newton iteration starts, the tears' inits."""
    values = []
    for v in block.tears:
        init = e.system.inits.get(v)
        values.append(e.code(init[0]) if init else "0.0")
    start = "np.array([" + ", ".join(values) + "], dtype=float)"
    return f"[{start}, {start}]"  # the last solution, then the start values again


def _subtask_names(plan: Plan) -> set[str]:
    """Names that subtask functions take or compute: they shadow, so they are never aliased."""
    out = set()
    for step in plan.steps:
        if isinstance(step, Call):
            for sub in step.subplans:
                out |= set(sub.inputs) | set(sub.computed()) | set(sub.targets)
    return out


def _all_blocks(steps):
    for step in steps:
        if isinstance(step, Block):
            yield step
        elif isinstance(step, Call):
            for sub in step.subplans:
                yield from _all_blocks(sub.steps)


def _source_text(name: str, eq: FlatEquation) -> str:
    """A source set aside, as the input's assignment: `sv.U := Uamp*ramp(time, 0, tstep)`."""
    local = next(v for v in eq.template.variables if eq.qualified(v) == name)
    solved = eq.solution(eq.template.variables.index(local))
    if solved is None:
        return f"0 = {expr_text(eq.residual())}"
    return f"{name} := {expr_text(solved)}"


def _leftover_text(eq: FlatEquation) -> str:
    return eq.origin or f"0 = {expr_text(eq.residual())}"


# where a sentence ends: a full stop before a capital (not "Fig. 5", not "e.g. the")
_SENTENCE_END = re.compile(r"\.\s+(?=[A-Z])")


def plot_title(doc: str, width: int = 64) -> str:
    """A plot's title from a documentation comment: its first paragraph where that is short,
    else the sentences of it that fit in `width`, else its first sentence, whole (the plot
    wraps it; a title is never cut mid-sentence)."""
    lines = []
    for line in doc.strip().splitlines():
        if not line.strip():
            break
        lines.append(line.strip())
    paragraph = " ".join(lines)
    if len(paragraph) <= width:
        return paragraph
    ends = [m.start() + 1 for m in _SENTENCE_END.finditer(paragraph)]
    fitting = [end for end in ends if end <= width]
    if fitting:
        return paragraph[:fitting[-1]]
    return paragraph[:ends[0]] if ends else paragraph


def _simulate_code(system: System, simulate: ast.Simulate | None, e: Emitter):
    if simulate is None:
        return [], []
    root = system.root
    convert = ToSympy(lambda path: None if path.dotted in ("pi", "e")
                      and root.member(path.dotted) is None else path.dotted, root.functions)
    settings = []
    for s in simulate.settings:
        if s.name in ("method", "init", "backend"):
            settings.append((s.name, repr(s.value.dotted), place_of(s.span)))
        elif s.name == "events":
            on = isinstance(s.value, ast.Bool) and s.value.value
            settings.append((s.name, repr(on), place_of(s.span)))
        elif s.name == "record":
            continue
        else:
            settings.append((s.name, e.code(convert(s.value)), place_of(s.span)))
    sweeps = []
    for sw in simulate.sweeps:
        args = ", ".join(e.code(convert(a)) for a in sw.args)
        sweeps.append((sw.target.dotted, sw.kind, f"({args},)" if args else "()",
                       place_of(sw.span)))
    return settings, sweeps
