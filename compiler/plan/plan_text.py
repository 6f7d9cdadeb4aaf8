"""A plan as text (for people), JSON (for programs) and DOT (for graphviz): the same plan."""

from __future__ import annotations

import json
import os
import re

from ...runtime.model_api import native_refusal
from ..diagnostics import SpecError, error
from ..front.builtins import FIXED_STEP_METHODS
from ..flat.flatten import System
from ..flat.spec_text import equation_text, expr_text, residual_text
from .balance import balance
from .events import equation_crossings
from .array_plan import array_step_text
from .planner import prune, step_inputs, synthesize
from .steps import ArrayStep, Assign, Block, Call, Check, Plan, outputs_of


def _place(span) -> str:
    return f"{os.path.basename(span.file)}:{span.line}" if span else ""


_TIMES = {1: "once", 2: "twice"}


def _call_text(step: Call) -> str:
    r = step.relation
    subtasks = [f"[{', '.join(s.inputs)} -> {', '.join(s.targets)}]" for s in step.subplans]
    args = ", ".join(subtasks + list(r.inputs))
    return f"{', '.join(r.outputs)} := {r.template.module}.{r.template.func}({args})"


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}{'' if n == 1 else 's'}"


def text(plan: Plan, system: System) -> str:
    lines = []
    n_blocks = sum(1 for s in plan.steps if isinstance(s, Block))
    n_steps = len(plan.steps)
    head = f"plan for `{system.root.name}`"
    head += " (dynamics)" if plan.problem == "dynamics" else f": {plan.problem}"
    lines.append(f"{head}: {_count(n_steps, 'step')}, {_count(n_blocks, 'loop block')}")
    if plan.problem == "dynamics":
        states = [n for n in plan.inputs if n not in system.discrete]
        discrete = [n for n in plan.inputs if n in system.discrete]
        lines.append(f"given: time, {_count(len(states), 'state')} "
                     f"({_states_text(system) or 'none'}), "
                     + (f"{len(discrete)} discrete ({', '.join(discrete)}), " if discrete else "")
                     + f"{_count(len(system.params), 'parameter')}")
    else:
        lines.append(f"given: {', '.join(plan.inputs) or 'nothing'}; "
                     f"{_count(len(system.params), 'parameter')}")
    lines.append(f"wanted: {names_text(plan.targets)}")
    reduction = system.reduction
    if reduction is not None:
        lines.append(f"index reduction: {_count(len(reduction.differentiated), 'equation')} "
                     "differentiated; states kept: " + (", ".join(reduction.states) or "none")
                     + "; demoted to algebraic: " + (", ".join(reduction.demoted) or "none"))
        for eq, times in reduction.differentiated:
            body = f"{equation_text(eq)}  {_TIMES.get(times, f'{times} times')}"
            lines.append(f"{'':>8}{body:<56}  {_place(eq.span)}")
    if plan.problem == "dynamics":

        switches = len(equation_crossings(plan, system))
        if system.whens or switches:
            statements = sum(1 for w in system.whens if w.branch == 0)  # elsewhen: one
            lines.append(f"events: {_count(statements, '`when`')}, "
                         f"{_count(switches, 'relation')} of `if`s watched; a sweep with events "
                         "runs member by member")
        if system.delays:
            lines.append(f"delays: {_count(len(system.delays), '`delay`')}, read from the "
                         "run's history (a delay-differential equation: member by member)")
            for node, span in system.delays:
                lines.append(f"{'':>8}{expr_text(node):<56}  {_place(span)}")
        lines.append(_backend_line(plan, system))
    if system.connections:
        lines.append(f"connections: {_count(len(system.connections), 'set')}, each its across "
                     "members equal and its flows summing to 0")
        for prefix, joined in system.connections:
            body = "connect(" + ", ".join(prefix + p for p in joined.poles) + ")"
            lines.append(f"{'':>8}{body:<56}  {_place(joined.span)}")
    if system.unconnected:
        lines.append("connected to nothing, so their flows are 0: "
                     + ", ".join(name for name, _ in system.unconnected))
    lines.append("")
    _steps(plan.steps, lines, "", system)
    return "\n".join(lines) + "\n"


def _steps(steps, lines, prefix, system: System) -> None:
    width = 56
    for i, step in enumerate(steps, start=1):
        number = f"{prefix}{i}"
        static = " (once)" if step.static else ""
        if isinstance(step, Assign):
            body = f"{step.target} := {expr_text(step.expr)}"
            lines.append(f"{number:>6}  {body:<{width}}  {_place(step.span)}{static}")
        elif isinstance(step, Call):
            lines.append(f"{number:>6}  {_call_text(step):<{width}}  {_place(step.span)}{static}")
            for k, sub in enumerate(step.subplans, start=1):
                lines.append(f"{'':>6}  subtask {k}: {sub.problem}")
                _steps(sub.steps, lines, f"{number}.{k}.", system)
        elif isinstance(step, Check):
            body = f"check {expr_text(step.assertion.cond)}"
            lines.append(f"{number:>6}  {body:<{width}}  {_place(step.span)}{static}")
        elif isinstance(step, ArrayStep):
            body, loops = array_step_text(step)
            lines.append(f"{number:>6}  {body:<{width}}  {_place(step.span)}  "
                         f"({_count(step.equation.size, 'element')}{loops})")
        else:
            _block(step, number, lines, static)


def _states_text(system: System) -> str:
    """The states, the elements of an array as ranges: `x[1:1000]`, `p[2:99]`."""
    names = [n for n in system.states if n not in system.discrete]
    return names_text(names + [f"{a.name}[1:{a.size}]" for a in system.state_arrays])


_ELEMENT = re.compile(r"(der\()?(.+)\[(\d+)\](\))?")


def names_text(names) -> str:
    """Names, those of an array's elements (and of their derivatives) as ranges of them:
    `x[1:1000]`, `der(x[2:99])`, each where its first element stands."""
    elements: dict[tuple[str, str], list[int]] = {}
    out: list = []
    for name in names:
        found = _ELEMENT.fullmatch(name)
        if found is None or bool(found[1]) != bool(found[4]):
            out.append(name)
            continue
        key = (found[1] or "", found[2])
        if key not in elements:
            elements[key] = []
            out.append(key)
        elements[key].append(int(found[3]))
    return ", ".join(item if isinstance(item, str) else _ranges(*item, sorted(elements[item]))
                     for item in out)


def _ranges(der: str, name: str, indices: list[int]) -> str:
    runs: list[list[int]] = []
    for k in indices:
        if runs and k == runs[-1][1] + 1:
            runs[-1][1] = k
        else:
            runs.append([k, k])
    close = ")" if der else ""
    return ", ".join(f"{der}{name}[{a}]{close}" if a == b else f"{der}{name}[{a}:{b}]{close}"
                     for a, b in runs)


def _backend_line(plan: Plan, system: System) -> str:
    """Where a run of the plan goes: the native backend, or the Python backend and why."""
    settings = {st.name: st.value for st in system.simulate.settings} if system.simulate else {}
    chosen = settings.get("backend")
    if chosen is not None and chosen.dotted == "python":
        return "backend: python, as the simulate block says"
    method = settings["method"].dotted if "method" in settings else "lsoda"
    tears = sum(len(s.tears) for s in plan.steps if isinstance(s, Block) and not s.static)
    why = native_refusal(any(isinstance(s, Call) for s in plan.steps),
                 len([n for n in plan.inputs if n not in system.discrete]),
                 len(plan.computed()), bool(system.delays))
    if why is not None:
        return f"backend: python: {why}"
    if method in FIXED_STEP_METHODS:
        return (f"backend: native (CasADi: each `{method}` step compiled"
                + (f", the {_count(tears, 'tear')} of the loop blocks by Newton at every stage"
                   if tears else "") + "; the members of a sweep in parallel threads)")
    if tears:
        return (f"backend: native (CasADi, SUNDIALS IDAS: the {_count(tears, 'tear')} of the "
                "loop blocks as algebraic variables; the members of a sweep in parallel threads)")
    return "backend: native (CasADi, SUNDIALS CVODES; the members of a sweep in parallel threads)"


def _block(step: Block, number: str, lines, static: str) -> None:
    eqs = len(step.equations)
    unknowns = ", ".join(step.unknowns) if len(step.unknowns) <= 8 else \
        f"{len(step.unknowns)} unknowns (the tears, then in the order below)"
    lines.append(f"{number:>6}  block {step.number}: {eqs} equation{'s' if eqs > 1 else ''} "
                 f"solved together for {unknowns}{static}")
    for t in step.tears:
        start = "no start value: starts at 0" if t in step.no_start else "starts at its init"
        lines.append(f"{'':>8}iterate  {t}  ({start})")
    if step.linear:
        lines.append(f"{'':>8}linear in its unknowns: one Newton step solves it")
    for k, s in enumerate(step.steps, start=1):
        body = f"{s.target} := {expr_text(s.expr)}"
        lines.append(f"{number + '.' + str(k):>10}  {body:<52}  {_place(s.span)}")
    for eq in step.residuals:
        body = residual_text(eq)
        lines.append(f"{'':>8}residual  {body:<50}  {_place(eq.span)}")


def _span_json(span):
    if span is None:
        return None
    return {"file": span.file, "line": span.line, "column": span.column}


def _step_json(step):
    base = {"static": step.static, "place": _span_json(step.span)}
    if isinstance(step, Assign):
        return {"kind": "assign", "target": step.target, "expr": expr_text(step.expr), **base}
    if isinstance(step, Call):
        r = step.relation
        return {"kind": "call", "function": f"{r.template.module}.{r.template.func}",
                "inputs": list(r.inputs), "outputs": list(r.outputs),
                "subtasks": [{"inputs": list(s.inputs), "outputs": list(s.targets),
                              "steps": [_step_json(x) for x in s.steps]} for s in step.subplans],
                **base}
    if isinstance(step, Check):
        return {"kind": "check", "condition": expr_text(step.assertion.cond),
                "message": step.assertion.message, **base}
    if isinstance(step, ArrayStep):
        body, loops = array_step_text(step)
        return {"kind": "array", "assign": body, "elements": step.equation.size,
                "loops": [list(loop) for loop in step.equation.template.loops], **base}
    return {
        "kind": "block", "number": step.number, "unknowns": list(step.unknowns),
        "tears": list(step.tears), "no_start": list(step.no_start), "linear": step.linear,
        "steps": [_step_json(s) for s in step.steps],
        "residuals": [{"expr": expr_text(e.residual()), "place": _span_json(e.span)}
                      for e in step.residuals],
        **base,
    }


def to_json(plan: Plan, system: System) -> str:
    data = {
        "component": system.root.name,
        "problem": plan.problem,
        "inputs": list(plan.inputs),
        "targets": list(plan.targets),
        "states": system.all_states(),
        # of the equations one by one (`check` unrolls to count them): none for arrays kept whole
        "balance": None if system.array_equations else balance(system).as_json(),
        "connections": [{"poles": [prefix + p for p in joined.poles],
                         "place": _span_json(joined.span)}
                        for prefix, joined in system.connections],
        "unconnected": [name for name, _ in system.unconnected],
        "whens": [{"place": _span_json(w.span), "sample": w.sample is not None,
                   "condition": None if w.cond is None else expr_text(w.cond)} for w in system.whens],
        "index_reduction": None if system.reduction is None else {
            "differentiated": [{"equation": equation_text(eq), "times": times,
                                "place": _span_json(eq.span)}
                               for eq, times in system.reduction.differentiated],
            "states": list(system.reduction.states),
            "demoted": list(system.reduction.demoted),
        },
        "steps": [_step_json(s) for s in plan.steps],
    }
    if plan.problem == "dynamics":
        line = _backend_line(plan, system)
        native = line.startswith("backend: native")
        data["backend"] = {"name": "native" if native else "python",
                           "why": line.split(": ", 2)[-1] if not native else None}
    return json.dumps(data, indent=2) + "\n"


def _dot_string(*lines: str) -> str:
    """A DOT string of several lines: quotes and backslashes escaped, `\\n` between lines."""
    escaped = (line.replace("\\", "\\\\").replace('"', '\\"') for line in lines)
    return '"' + "\\n".join(escaped) + '"'


def _short(text: str, width: int = 60) -> str:
    return text if len(text) <= width else text[: width - 3] + "..."


def _dot_label(number: int, step) -> tuple[str, ...]:
    """What a step computes, as the text format writes it, in a few short lines."""
    if isinstance(step, Block):
        eqs = len(step.equations)
        return (f"{number}: block {step.number}, {_count(eqs, 'equation')}",
                _short(f"tears: {', '.join(step.tears)}"))
    if isinstance(step, Check):
        return (f"{number}: " + _short(f"check {expr_text(step.assertion.cond)}"),)
    if isinstance(step, Call):
        return (f"{number}: " + _short(_call_text(step)),)
    if isinstance(step, ArrayStep):
        return (f"{number}: " + _short(array_step_text(step)[0]),)
    return (f"{number}: " + _short(f"{step.target} := {expr_text(step.expr)}"),)


def to_dot(plan: Plan, system: System) -> str:
    """Variables as ellipses, steps as boxes (what they compute, their place as a tooltip),
    edges along the data flow."""
    lines = [f"digraph {_dot_string(system.root.name)} {{", "  rankdir=LR;",
             "  node [fontname=\"Helvetica\", fontsize=10];"]
    seen = set()

    def var(name):
        if name not in seen:
            seen.add(name)
            shape = "doublecircle" if name in plan.targets else "ellipse"
            lines.append(f"  {_dot_string(name)} [shape={shape}];")
        return _dot_string(name)

    for i, step in enumerate(plan.steps, start=1):
        node = f"\"step {i}\""
        look = {Block: 'shape=box, style=filled, fillcolor="#ffe7c2"',
                Check: "shape=octagon"}.get(type(step), "shape=box")
        places = [e.span for e in step.equations] if isinstance(step, Block) else [step.span]
        shown = list(dict.fromkeys(_place(p) for p in places if p))
        more = f" and {len(shown) - 8} more" if len(shown) > 10 else ""
        tooltip = _dot_string(", ".join(shown[:8] if more else shown) + more)
        lines.append(f"  {node} [{look}, label={_dot_string(*_dot_label(i, step))}, "
                     f"tooltip={tooltip}];")
        for v in sorted(step_inputs(step, system)):
            lines.append(f"  {var(system.variables[v].name)} -> {node};")
        for name in outputs_of(step):
            lines.append(f"  {node} -> {var(name)};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def explanation(system: System, plan: Plan, name: str) -> str:
    """How the plan computes `name`: the steps it takes, in order (`plan --explain`)."""
    if name in plan.inputs:
        return f"`{name}` is given (an input of the problem)"
    steps = prune(list(plan.steps), [system.index[name]], system)
    if not steps:
        raise error(f"`{name}` is not computed by this plan; try --why-not {name}")
    lines = [f"how `{name}` is computed: {len(steps)} step{'s' if len(steps) != 1 else ''}"]
    _steps(steps, lines, "", system)
    return "\n".join(lines)


def why_not(system: System, plan: Plan, inputs, name: str) -> str:
    """Why the plan does not compute `name` (`plan --why-not`): what is missing for it."""
    if name in plan.computed():
        return f"`{name}` is computed by this plan: see --explain {name}"
    if name in plan.inputs:
        return f"`{name}` is given (an input of the problem)"
    known = list(system.states) + list(inputs)  # the dynamics have no inputs
    try:
        synthesize(system, f"-> {name}", known, [name], [], None)
    except SpecError as exc:
        lines = [f"`{name}` is not computed: " + exc.diagnostics[0].message]
        lines += [f"  {message}" + (f" ({span})" if span else "")
                  for message, span in exc.diagnostics[0].notes]
        return "\n".join(lines)
    return (f"`{name}` could be computed, but no target of the problem needs it, so the plan "
            "leaves it out")
