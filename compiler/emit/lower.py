"""The plan's steps as Python statements: assignments, host calls, loop blocks, checks.

One line a step, in the plan's order, each with the place it came from. An assignment that
only copies a name is not written: its uses read the name (an alias). A relation calls its
host function, its subtasks as nested functions. A loop block becomes a module-level function
of the tears that returns the residuals, their Jacobian (forward mode along the block's
explicit steps) and scales, which the runtime's Newton iteration solves; the statement in the
plan's place calls it.
"""

from __future__ import annotations

from ..flat.flatten import FlatEquation, System
from ..plan.steps import ArrayStep, Assign, Block, Call, Check, outputs_of
from .derivatives import ForwardMode, sum_code
from .emitter import Emitter
from .floats import with_math
from .lines import Lines, comment_of, place_of


def write_steps(e: Emitter, steps, out: Lines, in_time: bool, nested: bool = False) -> None:
    """The statements of `steps` into `out`; `in_time` where they run at a time `t` (not once
    per run), `nested` inside a subtask's function (whose names shadow: no aliases)."""
    for step in steps:
        place = place_of(step.span)
        for name in outputs_of(step):
            e.places.setdefault(e.names[name], place)
        if e.arrays is not None and in_time and not nested:
            _write_arrays(e, step, steps, out)
            continue
        _write_step(e, step, steps, out, in_time, nested)


def _write_arrays(e: Emitter, step, steps, out: Lines) -> None:
    """A step of a model with arrays kept whole: an array step's statement, or a plain one's
    with the elements it computes stored into their arrays."""
    if isinstance(step, ArrayStep):
        e.arrays.write(step, out)
        return
    _write_step(e, step, steps, out, True, False)
    e.arrays.store(outputs_of(step), out)


def _write_step(e: Emitter, step, steps, out: Lines, in_time: bool, nested: bool) -> None:
    if isinstance(step, Assign):
        code = e.solution_code(step)
        if not nested and code.isidentifier() and step.target not in e.keep:
            e.aliases[step.target] = code
            return
        out.line(f"{e.ident(step.target)} = {code}", comment_of(step.span))
    elif isinstance(step, Call):
        write_call(e, step, out, in_time)
    elif isinstance(step, Block):
        write_block(e, step, out, in_time, [c for c in steps if isinstance(c, Check)])
    elif isinstance(step, Check):
        a = step.assertion
        t = "t" if in_time else "None"
        out.line(f"rt.check({e.code(a.cond)}, {a.message!r}, {place_of(a.span)}, {t})",
                 comment_of(a.span))


def host_ident(e: Emitter, relation) -> str:
    """The module-level name of a relation's host function, one per (module, function, folder)."""
    t = relation.template
    key = (t.module, t.func, t.directory)
    if key not in e.hosts:
        e.hosts[key] = f"host_{len(e.hosts) + 1}_{t.func}"
    return e.hosts[key]


def write_call(e: Emitter, step: Call, out: Lines, in_time: bool) -> None:
    relation = step.relation
    fn = host_ident(e, relation)
    args = []
    for sub in step.subplans:
        e.subtask_counter += 1
        name = f"subtask_{e.subtask_counter}"
        params = ", ".join(e.ident(n) for n in sub.inputs)
        out.line(f"def {name}({params}):", comment_of(relation.span))
        inner = Lines(out.indent + 1)
        write_steps(e, sub.steps, inner, in_time, nested=True)
        results = [e.ident(n) for n in sub.targets]
        inner.line("return " + (results[0] if len(results) == 1 else ", ".join(results)))
        out.lines.extend(inner.lines)
        args.append(name)
    args += [e.ident(n) for n in relation.inputs]
    outputs = ", ".join(e.ident(n) for n in relation.outputs)
    place = place_of(relation.span)
    t = "t" if in_time else "None"
    n_out = len(relation.outputs)
    if relation.template.scalar:
        call = f"rt.member_by_member({fn}, {n_out}, {place}, {t}, {', '.join(args)})"
    else:
        call = f"rt.call_host({fn}, {n_out}, {place}, {t}, {', '.join(args)})"
    out.line(f"{outputs} = {call}", comment_of(relation.span))


def write_block(e: Emitter, block: Block, out: Lines, in_time: bool, checks=()) -> None:
    """The block's function (and its variant on floats) into e.functions, its BlockInfo into
    e.blocks, and into `out` the call that solves it (with a function of the `checks` that
    read its unknowns, run on the solution)."""
    n = block.number
    fn = f"block_{n}"
    tears = list(block.tears)
    unknowns = list(block.tears) + [s.target for s in block.steps]
    body = Lines(1)
    body.line(", ".join(e.ident(v) for v in tears) + (", = x" if len(tears) == 1 else " = x"))
    gradient: dict[str, dict[int, str]] = {v: {k: "1"} for k, v in enumerate(tears)}
    forward = ForwardMode(e, body)
    for s in block.steps:
        code = e.solution_code(s)
        if code.isidentifier() and s.target not in e.keep:
            e.aliases[s.target] = code
        else:
            body.line(f"{e.ident(s.target)} = {code}", comment_of(s.span))
        forward.assign(s, gradient, "d")
    residuals, jacobian, scales = [], [], []
    for i, eq in enumerate(block.residuals):
        residuals.append(e.residual_code(eq))
        scales.append(e.scale_code(eq))
        terms = forward.terms(eq, None, gradient, f"residual{i}")
        jacobian.append([sum_code(terms.get(k, [])) for k in range(len(tears))])
    body.line("residuals = (" + ", ".join(residuals) + ("," if len(residuals) == 1 else "")
              + ")")
    rows = ["(" + ", ".join(row) + ("," if len(row) == 1 else "") + ")" for row in jacobian]
    body.line("jacobian = (" + ", ".join(rows) + ("," if len(rows) == 1 else "") + ")")
    body.line("scales = (" + ", ".join(scales) + ("," if len(scales) == 1 else "") + ")")
    results = list(dict.fromkeys(e.ident(v) for v in unknowns))  # aliases share a name
    body.line("return residuals, jacobian, scales, "
              f"({', '.join(results)}{',' if len(results) == 1 else ''})")
    # A module-level function that takes what it reads from outside as one tuple: a nested
    # function closing over thousands of names would compile in quadratic time. What it
    # reads comes from the plan, not from the words of its code, where a spec name such as
    # `where` (of np.where) would be taken for a read.
    reads = names_read(e, block)
    assigned = {e.ident(v) for v in unknowns}
    env = (["t"] if "time" in reads else []) + \
        sorted({e.ident(name) for name in reads if name != "time"} - assigned)
    header = [f"def {fn}(x, env):",
              f'    """Block {n}: {len(block.equations)} equations solved together, torn to '
              f'{len(tears)}: {", ".join(tears)}."""']
    if env:
        header.append(f"    {', '.join(env)}, = env")
    e.functions.append("\n".join(header + body.lines))
    float_fn = "None"
    float_body = with_math(body.text())
    if float_body is not None and float_body != body.text():
        float_fn = f"{fn}_floats"
        e.functions.append("\n".join(
            [f"def {float_fn}(x, env):",
             f'    """Block {n} on the floats of a single member (`math` in place of numpy)."""']
            + header[2:] + [float_body]))
    t = "t" if in_time else "None"
    targets = ", ".join(results)
    mine = set(unknowns)
    relevant = [c for c in checks if mine & set(c.assertion.variables)]
    check_fn = "None"
    if relevant:
        check_fn = f"checks_{n}"
        out.line(f"def {check_fn}({targets}):")
        for c in relevant:
            a = c.assertion
            out.line(f"    rt.check({e.code(a.cond)}, {a.message!r}, {place_of(a.span)}, "
                     f"{t})", comment_of(a.span))
    env_tuple = f"({', '.join(env)},)" if env else "()"
    out.line(f"{targets}{',' if len(results) == 1 else ''} = rt.solve_block("
             f"{fn}, {env_tuple}, START_{n}, BLOCK_{n}, {t}, {check_fn}, {float_fn})")
    places = ", ".join(place_of(eq.span) for eq in block.residuals)
    constraint = _constraint_hint(e.system, block)
    options = (f", {constraint!r}" if constraint else "") + \
        (", linear=True" if block.linear else "")
    e.blocks.append(f"BLOCK_{n} = rt.BlockInfo({n}, {tuple(tears)!r}, [{places}]"
                    f"{options})")


def names_read(e: Emitter, step) -> set[str]:
    """The spec names (and `time`) that a step's statements read: an assignment's solution's,
    a block's (its assignments' and its residuals'), a relation's inputs and what its
    subtasks read, the names in an assertion's condition."""
    if isinstance(step, Assign):
        return e.solution_reads(step)
    if isinstance(step, ArrayStep):
        return e.arrays.reads(step)
    if isinstance(step, Block):
        out = set().union(*(e.solution_reads(s) for s in step.steps))
        return out.union(*(equation_names(eq) for eq in step.residuals))
    if isinstance(step, Call):
        out = set(step.relation.inputs)
        for sub in step.subplans:
            for inner in sub.steps:
                out |= names_read(e, inner)
        return out
    return {s.name for s in step.assertion.cond.free_symbols}


def equation_names(eq: FlatEquation) -> set[str]:
    """The names that the code of an equation's residual reads: its parameters and variables,
    and `time`."""
    return set(eq.names) | ({"time"} if eq.template.uses_time else set())


def _constraint_hint(system: System, block: Block) -> str:
    """What it means when a block of constraints among states fails: the states that index
    reduction chose stop determining the others there."""
    reduction = system.reduction
    if reduction is None or not any(id(eq) in reduction.involved for eq in block.equations):
        return ""
    demoted = ", ".join(reduction.demoted[:3])
    return (f"the states that index reduction chose ({', '.join(reduction.states)}) stop "
            f"determining the others here; prefer other states with a hint (`state {demoted};`)")
