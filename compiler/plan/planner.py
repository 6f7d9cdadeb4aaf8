"""The planner: from what is known and what is wanted, synthesize the program.

1. Forward chaining (CoCoViLa's structural synthesis): an equation with one unknown left, or a
   relation with all its inputs known, fires. Counters per equation keep this linear.
2. Where chaining stops short, the rest is simultaneous: a maximum matching of equations to
   unknowns and its strongly connected components, in block lower triangular order, give the
   blocks; `tearing` makes each block explicit but for a few iteration variables. Chaining then
   resumes, since a solved block may ready a relation.
3. Backward from the targets, every step that no target needs is dropped.
4. Diagnostics from the same graph: unreachable targets with a minimal set of extra inputs,
   equations left over, over-determined blocks.
"""

from __future__ import annotations

from collections import deque

from ..structure.blt import block_order
from ..diagnostics import Diagnostic, SpecError
from ..flat.flatten import System
from ..flat.spec_text import equation_text
from .steps import ArrayStep, Assign, Block, Call, Check, Plan, outputs_of
from ..flat.symbolic import TIME
from ..structure.matching import maximum_matching
from ..structure.tearing import tear_block


class _Incidence:
    """The integer graph the algorithms see: which variables each equation and relation uses."""

    def __init__(self, system: System):
        self.system = system
        n = len(system.variables)
        self.eq_vars = [e.variables for e in system.equations]
        self.var_eqs: list[list[int]] = [[] for _ in range(n)]
        for i, vs in enumerate(self.eq_vars):
            for v in vs:
                self.var_eqs[v].append(i)
        index = system.index
        self.rel_inputs = [tuple(index[n] for n in r.inputs if n in index) for r in system.relations]
        self.rel_outputs = [tuple(index[n] for n in r.outputs) for r in system.relations]
        self.var_rels: list[list[int]] = [[] for _ in range(n)]
        for i, vs in enumerate(self.rel_inputs):
            for v in vs:
                self.var_rels[v].append(i)

    def _local(self, e: int, v: int):
        """Equation e's template and v's name in it."""
        eq = self.system.equations[e]
        return eq.template, eq.template.variables[eq.variables.index(v)]

    def solvable(self, e: int, v: int) -> bool:
        template, local = self._local(e, v)
        return template.solution(local) is not None

    def awkward(self, e: int, v: int) -> bool:
        """Whether the solution for v has a kink or a root, which another equation may avoid."""
        template, local = self._local(e, v)
        return template.awkward(local)


class _Synthesis:
    """One planning run: known variables in, steps out (not yet pruned)."""

    def __init__(self, system: System, known: set[int], excluded_relations=frozenset(),
                 block_counter=None, inc: _Incidence | None = None):
        self.system = system
        self.inc = inc if inc is not None else _Incidence(system)
        self.known = bytearray(len(system.variables))
        for v in known:
            self.known[v] = 1
        self.count = [sum(1 for v in vs if not self.known[v]) for vs in self.inc.eq_vars]
        self.rel_count = [sum(1 for v in vs if not self.known[v]) for vs in self.inc.rel_inputs]
        self.used = bytearray(len(system.equations))
        self.excluded_relations = excluded_relations
        self.fired_relations: set[int] = set()
        self.steps: list = []
        self.queue: deque = deque()
        self.block_counter = block_counter if block_counter is not None else [0]
        self.hints = system.tears
        self.has_init = set(system.inits)
        for e, c in enumerate(self.count):
            if c <= 1:
                self.queue.append(("eq", e))
        for r, c in enumerate(self.rel_count):
            if c == 0:
                self.queue.append(("rel", r))

    # ---- bookkeeping ---------------------------------------------------------------------------

    def settle(self, v: int) -> None:
        if self.known[v]:
            return
        self.known[v] = 1
        for e in self.inc.var_eqs[v]:
            self.count[e] -= 1
            if self.count[e] <= 1 and not self.used[e]:
                self.queue.append(("eq", e))
        for r in self.inc.var_rels[v]:
            self.rel_count[r] -= 1
            if self.rel_count[r] == 0:
                self.queue.append(("rel", r))

    def unknown_of(self, e: int) -> int | None:
        for v in self.inc.eq_vars[e]:
            if not self.known[v]:
                return v
        return None

    # ---- 1. chaining ---------------------------------------------------------------------------

    def chain(self) -> bool:
        progress = False
        retry_relations = []
        while True:
            while self.queue:
                kind, i = self.queue.popleft()
                if kind == "eq":
                    if self.used[i] or self.count[i] != 1:
                        continue
                    v = self.unknown_of(i)
                    self.used[i] = 1
                    self.steps.append(self.assign_or_block(i, v))
                    self.settle(v)
                    progress = True
                elif self.fire_relation(i):
                    progress = True
                elif i not in self.fired_relations and i not in self.excluded_relations:
                    retry_relations.append(i)
            # A relation whose subtasks were not solvable yet may be now.
            again = [r for r in retry_relations if r not in self.fired_relations]
            retry_relations = []
            fired = False
            for r in again:
                if self.fire_relation(r):
                    fired = progress = True
                else:
                    retry_relations.append(r)
            if not fired:
                return progress

    def assign_or_block(self, e: int, v: int):
        eq = self.system.equations[e]
        position = eq.variables.index(v)
        name = self.system.variables[v].name
        if eq.template.solution(eq.template.variables[position]) is not None:
            return Assign(name, eq, position, False)
        self.block_counter[0] += 1
        return Block(self.block_counter[0], (name,), (name,), self._no_start([name]), (), (eq,),
                     False)

    def _no_start(self, names):
        return tuple(n for n in names if n not in self.system.inits)

    def fire_relation(self, r: int) -> bool:
        if r in self.fired_relations or r in self.excluded_relations or self.rel_count[r]:
            return False
        outputs = self.inc.rel_outputs[r]
        if all(self.known[v] for v in outputs):
            return False
        relation = self.system.relations[r]
        subplans = []
        for inputs, targets in relation.subtasks:
            sub = self.plan_subtask(r, inputs, targets)
            if sub is None:
                return False
            subplans.append(sub)
        self.fired_relations.add(r)
        self.steps.append(Call(relation, tuple(subplans), False))
        for v in outputs:
            self.settle(v)
        return True

    def plan_subtask(self, r: int, inputs, targets):
        index = self.system.index
        known = {v for v in range(len(self.known)) if self.known[v]}
        known |= {index[n] for n in inputs if n in index}
        sub = _Synthesis(self.system, known, self.excluded_relations | {r}, self.block_counter,
                         self.inc)
        sub.run()
        target_ids = [index[n] for n in targets]
        if not all(sub.known[v] for v in target_ids):
            return None
        steps = prune(sub.steps, target_ids, self.system)
        return Plan(f"[{', '.join(inputs)} -> {', '.join(targets)}]", tuple(inputs),
                    tuple(targets), tuple(steps))

    # ---- 2. blocks -----------------------------------------------------------------------------

    def solve_blocks(self) -> bool:
        inc = self.inc
        remaining = [e for e in range(len(self.count)) if not self.used[e] and self.count[e] >= 2]
        if not remaining:
            return False
        matched_var = maximum_matching(
            remaining, lambda e: [v for v in inc.eq_vars[e] if not self.known[v]])
        eq_of_var = {v: e for e, v in matched_var.items()}
        needed_by: dict[int, list[int]] = {e: [] for e in matched_var}
        for e in matched_var:
            for v in inc.eq_vars[e]:
                source = eq_of_var.get(v)
                if source is not None and source != e and not self.known[v]:
                    needed_by[source].append(e)
        progress = False
        for members in block_order(sorted(matched_var), needed_by.__getitem__):
            block_vars = {matched_var[e] for e in members}
            ready = all(
                self.known[v] or v in block_vars
                for e in members for v in inc.eq_vars[e]
            )
            if not ready or any(self.used[e] for e in members):
                continue
            if any(self.known[v] for v in block_vars):
                continue
            for e in members:
                self.used[e] = 1
            if len(members) == 1:
                step = self.assign_or_block(members[0], matched_var[members[0]])
            else:
                step = self.tear(members, sorted(block_vars))
            self.steps.append(step)
            for v in sorted(block_vars):
                self.settle(v)
            progress = True
        return progress

    def tear(self, equations, variables) -> Block:
        names = [v.name for v in self.system.variables]
        assignments, tears, residuals = tear_block(
            equations, variables, lambda e: self.inc.eq_vars[e], self.inc.solvable, names,
            self.hints, self.has_init, self.inc.awkward,
        )
        steps = []
        for e, v in assignments:
            eq = self.system.equations[e]
            steps.append(Assign(names[v], eq, eq.variables.index(v), False))
        self.block_counter[0] += 1
        tear_names = tuple(names[v] for v in tears)
        return Block(
            self.block_counter[0],
            tuple(names[v] for v in variables),
            tear_names,
            self._no_start(tear_names),
            tuple(steps),
            tuple(self.system.equations[e] for e in residuals),
            False,
        )

    def run(self) -> None:
        self.chain()
        while self.solve_blocks():
            self.chain()


# ---- pruning and finishing -----------------------------------------------------------------------


def step_inputs(step, system: System) -> set[int]:
    index = system.index
    if isinstance(step, Assign):
        inputs = set(step.equation.variables)
        inputs.discard(index[step.target])
        return inputs
    if isinstance(step, Block):
        own = {index[n] for n in step.unknowns}
        return {v for e in step.equations for v in e.variables} - own
    if isinstance(step, ArrayStep):
        return {index[n] for n in step.equation.scalar_names() if n in index}
    if isinstance(step, Call):
        out = {index[n] for n in step.relation.inputs if n in index}
        for sub in step.subplans:
            given = {index[n] for n in sub.inputs if n in index}
            computed = {index[n] for n in sub.computed()}
            for s in sub.steps:
                out |= step_inputs(s, system) - given - computed
        return out
    return {index[n] for n in step.assertion.variables}


def prune(steps, targets, system: System) -> list:
    """The steps that some target needs, in their order."""
    index = system.index
    needed = bytearray(len(system.variables))  # by variable id: no hashing in the hot loop
    for v in targets:
        needed[v] = 1
    kept = []
    for step in reversed(steps):
        if isinstance(step, Assign):  # most steps: no sets built for them
            if needed[step.variable]:
                kept.append(step)
                for v in step.equation.variables:
                    needed[v] = 1
        elif any(needed[index[n]] for n in outputs_of(step)):
            kept.append(step)
            for v in step_inputs(step, system):
                needed[v] = 1
    kept.reverse()
    return kept


def _mark_static(steps, system: System, dynamic_inputs: set[int]):
    """A step is static when it depends on parameters only: it is computed once per run."""
    index = system.index
    dynamic = bytearray(len(system.variables))  # by variable id
    for v in dynamic_inputs:
        dynamic[v] = 1
    out = []
    for step in steps:
        uses_time = False
        if isinstance(step, Assign):
            uses_time = step.equation.template.uses_time
        elif isinstance(step, Block):
            uses_time = any(e.template.uses_time for e in step.equations)
        elif isinstance(step, Call):
            uses_time = bool(step.subplans)  # a subtask's plan is rebuilt at every call
        elif isinstance(step, Check):
            uses_time = step.assertion.cond.has(TIME)
        if isinstance(step, Assign):  # most steps: no sets built for them
            target = step.variable
            outputs = (target,)
            inputs = [v for v in step.equation.variables if v != target]
        else:
            outputs = [index[n] for n in outputs_of(step)]
            inputs = step_inputs(step, system)
        static = not uses_time and not any(dynamic[v] for v in inputs)
        if not static:
            for v in outputs:
                dynamic[v] = 1
        out.append(_with_static(step, static) if static else step)  # planned as dynamic
    return out


def _with_static(step, static: bool):
    if isinstance(step, Assign):
        return Assign(step.target, step.equation, step.position, static)
    if isinstance(step, Call):
        return Call(step.relation, step.subplans, static)
    if isinstance(step, Block):
        return Block(step.number, step.unknowns, step.tears, step.no_start, step.steps,
                     step.residuals, static)
    return Check(step.assertion, static)


def _place_checks(steps, system: System, known: set[int]):
    """Insert each assertion right after the step that computes the last of its variables."""
    index = system.index
    position = {}
    for i, step in enumerate(steps):
        for n in outputs_of(step):
            position[index[n]] = i
    after: dict[int, list] = {}
    skipped = []
    for a in system.asserts:
        ids = [index[n] for n in a.variables]
        if all(v in position or v in known for v in ids):
            at = max((position[v] for v in ids if v in position), default=-1)
            after.setdefault(at, []).append(Check(a, False))
        else:
            skipped.append(a)
    out = list(after.get(-1, []))
    for i, step in enumerate(steps):
        out.append(step)
        out.extend(after.get(i, []))
    return out, skipped


def _renumber(steps):
    out, n = [], 0
    for step in steps:
        if isinstance(step, Block):
            n += 1
            step = Block(n, step.unknowns, step.tears, step.no_start, step.steps, step.residuals,
                         step.static)
        out.append(step)
    return out


def synthesize(system: System, problem: str, inputs: list[str], targets: list[str],
               soft_targets: list[str], span) -> Plan:
    """Plan `targets` from `inputs` (and every parameter, and `time`)."""
    index = system.index
    known = {index[n] for n in inputs if n in index}
    run = _Synthesis(system, known)
    run.run()
    target_ids = [index[n] for n in targets]
    missing = [v for v in target_ids if not run.known[v]]
    if missing:
        raise SpecError(_unreachable(system, run, known, target_ids, missing, span))
    errors, warnings, leftovers = _leftovers(system, run)
    if errors:
        raise SpecError(errors)
    if problem == "dynamics":  # checked numerically at every sample instead
        warnings = [w for w in warnings if not w.message.startswith("equation left over")]
    else:
        leftovers = []
    wanted = target_ids + [index[n] for n in soft_targets if run.known[index[n]]]
    wanted += [v for eq in leftovers for v in eq.variables]
    steps = prune(run.steps, wanted, system)
    steps, skipped = _place_checks(steps, system, known)
    for a in skipped:
        if problem == "dynamics":
            warnings.append(Diagnostic(
                "warning", "this assertion is never checked: some of its variables cannot be "
                "computed", a.span))
    steps = _mark_static(_renumber(steps), system, known)
    return Plan(problem, tuple(inputs), tuple(targets), tuple(steps), warnings,
                tuple(leftovers))


def _leftovers(system: System, run: _Synthesis):
    errors, warnings, leftovers = [], [], []
    in_block = {}
    for step in run.steps:
        if isinstance(step, Block) and len(step.unknowns) > 1:
            for n in step.unknowns:
                in_block[system.index[n]] = step
    for e, eq in enumerate(system.equations):
        if run.used[e] or run.count[e] != 0:
            continue
        blocks = {id(in_block[v]): in_block[v] for v in eq.variables if v in in_block}
        if blocks:
            block = next(iter(blocks.values()))
            notes = [("equation of the block", x.span) for x in block.equations]
            errors.append(Diagnostic(
                "error",
                f"structurally singular block: {len(block.equations) + 1} equations for "
                f"{len(block.unknowns)} unknowns ({', '.join(block.unknowns)}); this equation "
                "is one too many",
                eq.span, tuple(notes)))
        elif not eq.variables:
            warnings.append(Diagnostic(
                "warning", "this equation has no variables: it is not used", eq.span))
        else:
            names = ", ".join(f"`{system.variables[v].name}`" for v in eq.variables)
            warnings.append(Diagnostic(
                "warning",
                f"equation left over: its variables ({names}) are all computed by other means",
                eq.span))
            leftovers.append(eq)
    return errors, warnings, leftovers


def _unreachable(system: System, run: _Synthesis, known: set[int], targets, missing, span):
    names = [system.variables[v].name for v in missing]
    extra = minimal_extra_inputs(system, known, targets, run)
    message = "cannot compute " + ", ".join(f"`{n}`" for n in names)
    if extra and set(extra) == set(names):
        message += ": no equation or relation can be solved for " + (
            "it" if len(names) == 1 else "them")
    elif extra:
        message += "; it would be computable given " + ", ".join(f"`{n}`" for n in extra)
    notes = []
    for v in missing[:5]:
        notes.append((f"`{system.variables[v].name}` is declared here", system.variables[v].span))
    if system.overdetermined:

        message = ("cannot compute " + ", ".join(f"`{n}`" for n in names) + ": the model is "
                   f"structurally singular: {len(system.overdetermined)} equations bind fewer "
                   "variables than they are, whatever is differentiated (two ideal sources in "
                   "parallel, a state fixed twice), and leave others without one; drop or "
                   "change one of them")
        notes = [(f"over-determining: {equation_text(e)}", e.span)
                 for e in system.overdetermined[:12]]
        return Diagnostic("error", message, span, tuple(notes))
    singular = _underdetermined(system, run, missing)
    if singular:
        eqs, unknowns = singular
        notes.append((
            f"the equations that involve it are structurally singular: {len(eqs)} equations for "
            f"{len(unknowns)} unknowns ({', '.join(unknowns[:12])}"
            f"{', ...' if len(unknowns) > 12 else ''})",
            None,
        ))
        for e in eqs[:12]:
            notes.append(("equation", e.span))
    return Diagnostic("error", message, span, tuple(notes))


def _underdetermined(system: System, run: _Synthesis, missing):
    """The unused equations connected to the missing targets through unknown variables."""
    inc = run.inc
    seen_v, seen_e = set(missing), set()
    stack = list(missing)
    while stack:
        v = stack.pop()
        for e in inc.var_eqs[v]:
            if run.used[e] or e in seen_e:
                continue
            seen_e.add(e)
            for w in inc.eq_vars[e]:
                if not run.known[w] and w not in seen_v:
                    seen_v.add(w)
                    stack.append(w)
    if not seen_e:
        return None
    eqs = [system.equations[e] for e in sorted(seen_e)]
    return eqs, sorted(system.variables[v].name for v in seen_v)


def minimal_extra_inputs(system: System, known: set[int], targets, run: _Synthesis):
    """A set of extra inputs that makes every target computable, none of which can be dropped."""
    inc = run.inc
    target_set = set(targets)
    # Candidates: the unknown variables connected to the targets, nearest first.
    order, seen = [], set(v for v in targets if not run.known[v])
    frontier = deque(sorted(seen))
    while frontier:
        v = frontier.popleft()
        order.append(v)
        for e in inc.var_eqs[v]:
            for w in inc.eq_vars[e]:
                if not run.known[w] and w not in seen:
                    seen.add(w)
                    frontier.append(w)
        for r, outs in enumerate(inc.rel_outputs):
            if v in outs:
                for w in inc.rel_inputs[r]:
                    if not run.known[w] and w not in seen:
                        seen.add(w)
                        frontier.append(w)
    candidates = [v for v in order if v not in target_set] + [v for v in order if v in target_set]
    if len(candidates) > 400:
        candidates = candidates[:400]

    def reachable(extra) -> bool:
        trial = _Synthesis(system, known | set(extra), inc=inc)
        trial.run()
        return all(trial.known[v] for v in targets)

    if not candidates or not reachable(candidates):
        return []
    # The shortest prefix of the candidates that reaches the targets (doubling, then bisection).
    high = 1
    while not reachable(candidates[:high]):
        high *= 2
    low = high // 2
    while high - low > 1:
        middle = (low + high) // 2
        if reachable(candidates[:middle]):
            high = middle
        else:
            low = middle
    chosen = candidates[:high]
    for v in list(reversed(chosen)):  # then drop whatever is not needed
        trial = [w for w in chosen if w != v]
        if reachable(trial):
            chosen = trial
    return sorted(system.variables[v].name for v in chosen)


# ---- problems ----------------------------------------------------------------------------------


def plan_dynamics(system: System, record: list[str], wanted_at_start=()) -> Plan:
    targets = [f"der({s})" for s in system.states]
    targets += [r for r in record if r not in targets and r in system.index]
    soft = sorted({n for a in system.asserts for n in a.variables} | set(wanted_at_start))
    return synthesize(system, "dynamics", list(system.states), targets, soft, None)


def plan_goal(system: System, inputs: list[str], outputs: list[str], text: str, span) -> Plan:
    known = list(dict.fromkeys(list(system.states) + [n for n in inputs if n in system.index]))
    targets = [n for n in outputs if n in system.index]
    return synthesize(system, text, known, targets, [], span)

