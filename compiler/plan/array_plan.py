"""The plan of a system with array equations: each solved for one of its arrays over its whole
box (an ArrayStep), the other equations planned as always with what the array steps compute
known, and both put in one order by what each reads.

An element is computed once: by one array step, or by a plain equation (a chain's ends). The
elements an array step reads tell, by the writer of each, which steps come first; a loop
between an array step and others (or through its own elements) is no box computed at once,
and the model is unrolled instead (NotArrayForm, with the reason).
"""

from __future__ import annotations

import heapq

import numpy as np

from ..diagnostics import SpecError
from ..flat.arrays import NotArrayForm, array_key, array_of
from ..flat.flatten import System
from ..flat.spec_text import expr_text
from ..flat.symbolic import symbol
from .planner import step_inputs, synthesize
from .steps import ArrayStep, Plan, outputs_of


def plan_with_arrays(system: System, record: list[str], wanted=()) -> Plan:
    """The dynamics of `system`, its array equations as array steps."""
    _refuse_element_wise(system)
    steps = [ArrayStep(eq, _target(system, eq)) for eq in system.array_equations]
    writers = _writers(system, steps)
    known = list(system.states) + [v.name for v in system.variables
                                   if _given(system, v.name, writers)]
    targets = [f"der({s})" for s in system.states]
    for info in system.state_arrays:
        missing = np.flatnonzero(writers[f"der({info.name})"] < 0)
        targets += [f"der({info.element(k)})" for k in missing]
    reads = [_reads(system, step, writers) for step in steps]
    targets += sorted({n for names, _ in reads for n in names})
    targets += [r for r in record if r in system.index]
    unknown = [n for n in targets if n not in system.index]
    if unknown:
        raise NotArrayForm(f"no equation computes `{unknown[0]}`")
    soft = sorted({n for a in system.asserts for n in a.variables} | set(wanted))
    try:
        scalar = synthesize(system, "dynamics", known, list(dict.fromkeys(targets)),
                            [n for n in soft if n in system.index], None)
    except SpecError as exc:
        raise NotArrayForm(exc.diagnostics[0].message) from None
    order = _order(system, list(scalar.steps), steps, reads, writers)
    # what the array steps compute, as the plan prints it: `der(x[2:1000])`
    computed = tuple(array_step_text(step)[0].partition(" := ")[0] for step in steps)
    return Plan("dynamics", tuple(system.all_states()), computed + scalar.targets,
                tuple(order), scalar.warnings, scalar.leftovers)


def _refuse_element_wise(system: System) -> None:
    """The start problem and delays see elements one by one (the event iteration reads the
    elements it names from their arrays)."""
    names = set(system.delay_reads())
    names |= {n for eq in system.initial for n in eq.names}
    for name in sorted(names):
        if array_of(name, system.arrays) is not None:
            raise NotArrayForm(f"`{name}` takes part in a delay or the start problem")
    for name, (value, _) in system.array_inits.items():
        if any(s.name in system.index for s in value.free_symbols):
            raise NotArrayForm(f"the `init` of `{name}` reads variables")


def _target(system: System, eq) -> int:
    """The access an array equation computes: the one unknown access (der(x) of a state
    array, or an array that is no state), or of several, the derivative."""
    unknown = [k for k, a in enumerate(eq.accesses)
               if a.der or not (system.arrays[a.array].state or system.arrays[a.array].param)]
    ders = [k for k in unknown if eq.accesses[k].der]
    chosen = unknown if len(unknown) == 1 else ders
    if len(chosen) != 1:
        arrays = ", ".join(f"`{name}`" for name in dict.fromkeys(eq.access_name(k)
                                                                   for k in unknown))
        raise NotArrayForm(f"the equation at line {eq.span.line}, `{_equation_text(eq)} = 0`, "
                           f"could compute more than one of its arrays ({arrays})")
    if eq.solution(chosen[0]) is None:
        raise NotArrayForm(f"the equation at line {eq.span.line} cannot be solved for "
                           f"`{eq.access_name(chosen[0])}`")
    return chosen[0]


def _writers(system: System, steps: list[ArrayStep]) -> dict[str, np.ndarray]:
    """For each array (and each state array's derivative), the array step that computes each
    element (-1: none)."""
    writers = {}
    for info in system.arrays.values():
        if not info.param:  # a parameter array is given
            writers[array_key(info.name, info.state)] = np.full(info.size, -1)
    for number, step in enumerate(steps):
        name = step.equation.access_name(step.target)
        access = step.equation.accesses[step.target]
        elements = access.elements(step.equation.counts)
        if (writers[name][elements] >= 0).any():
            raise NotArrayForm(f"elements of `{name}` are computed by two array equations")
        writers[name][elements] = number
    return writers


def _given(system: System, name: str, writers) -> bool:
    """Whether an element the other equations name is known to them: a state, or computed by
    an array step."""
    found = array_of(name, system.arrays)
    if found is None:
        return False
    if found.info.state and not found.der:
        return True
    return found.key in writers and writers[found.key][found.index] >= 0


def _reads(system: System, step: ArrayStep, writers):
    """(the names of the scalar variables and elements the other steps must compute for an
    array step, the array steps whose elements it reads)."""
    eq = step.equation
    names = {n for n in eq.scalar_names() if n in system.index}
    steps: set[int] = set()
    for k, access in enumerate(eq.accesses):
        if k == step.target:
            continue
        info = system.arrays[access.array]
        if (info.state or info.param) and not access.der:
            continue
        key = eq.access_name(k)
        if key not in writers:
            raise NotArrayForm(f"`{key}`: `{info.name}` is no state")
        elements = access.elements(eq.counts)
        written = writers[key][elements]
        steps |= set(np.unique(written[written >= 0]).tolist())
        if (written < 0).sum() > 1000:
            raise NotArrayForm(f"`{key}` is read element by element from plain equations")
        names |= {array_key(info.element(e), access.der) for e in elements[written < 0]}
    return names, steps


def _order(system: System, scalar, arrays, reads, writers) -> list:
    """The scalar steps and the array steps in one order, each after what it reads."""
    count = len(scalar)
    producer = {n: k for k, s in enumerate(scalar) for n in outputs_of(s)}
    after: dict[int, set[int]] = {k: set() for k in range(count + len(arrays))}
    for j, (names, steps) in enumerate(reads):
        after[count + j] |= {producer[n] for n in names if n in producer}
        after[count + j] |= {count + s for s in steps}
    for k, s in enumerate(scalar):
        for v in step_inputs(s, system):
            found = array_of(system.variables[v].name, system.arrays)
            if found is not None and found.key in writers and writers[found.key][found.index] >= 0:
                after[k].add(count + int(writers[found.key][found.index]))
    for j in range(len(arrays)):
        if count + j in after[count + j]:
            raise NotArrayForm(f"the array equation at line {arrays[j].span.line} reads "
                               "elements it computes itself (a recurrence)")
    waiting = {k: len(v) for k, v in after.items()}
    before: dict[int, list[int]] = {k: [] for k in after}
    for k, deps in after.items():
        for d in deps:
            before[d].append(k)
    ready = [(0 if k >= count else 1, k) for k, n in waiting.items() if n == 0]
    heapq.heapify(ready)
    out = []
    while ready:
        _, k = heapq.heappop(ready)
        out.append(arrays[k - count] if k >= count else scalar[k])
        for m in before[k]:
            waiting[m] -= 1
            if waiting[m] == 0:
                heapq.heappush(ready, (0 if m >= count else 1, m))
    if len(out) < len(after):
        raise NotArrayForm("a loop runs through an array equation and the other equations")
    return out


def array_step_text(step: ArrayStep) -> tuple[str, str]:
    """(`der(x[2:1000]) := (x[1:999] - x[2:1000])/tau`, the loops where the elements are no
    range of one index: `, for i in 2:99, j in 2:99`)."""
    eq = step.equation
    loops = eq.template.loops
    texts = _access_texts(eq)
    target = texts[symbol(f"@{step.target}")].name
    body = f"{target} := {expr_text(step.expr.xreplace(texts))}"
    ranged = len(loops) == 1 and all(a.strides[0] == 1 for a in eq.accesses)
    return body, "" if ranged else ", for " + ", ".join(
        f"{name} in {lo}:{hi}" for name, lo, hi in loops)


def _equation_text(eq) -> str:
    """An array equation's residual in the plan's terms: `q[2:300] - k*(h[1:299] - h[2:300])`."""
    return expr_text(eq.qualified(eq.template.residual).xreplace(_access_texts(eq)))


def _access_texts(eq) -> dict:
    """Each access's placeholder `@k` -> its text as a symbol (`x[1:999]`)."""
    loops = eq.template.loops
    return {symbol(f"@{k}"): symbol(_access_text(eq, k, loops)) for k in range(len(eq.accesses))}


def _access_text(eq, k: int, loops) -> str:
    a = eq.accesses[k]
    if len(loops) == 1 and a.strides[0] == 1:
        index = f"{a.offset + 1}:{a.offset + loops[0][2] - loops[0][1] + 1}"
    else:
        constant = a.offset + 1 - sum(s * lo for s, (_, lo, _) in zip(a.strides, loops))
        terms = [(name if s == 1 else f"{s}*{name}") for s, (name, _, _) in zip(a.strides, loops)
                 if s]
        index = " + ".join(terms) or "0"
        if constant:
            index += f" {'+' if constant > 0 else '-'} {abs(constant)}"
    text = f"{a.array}[{index}]"
    return f"der({text})" if a.der else text
