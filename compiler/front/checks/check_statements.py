"""The checks of a component type's statements, and of its goals and `simulate` block.

`StatementChecker` checks the statements of behaviour (equations, `init`, relations, assertions,
`tear` and `state`, `connect`, `for`, `initial`), with `WhenChecker` for the `when`s: what a
statement may hold where it stands. `SimulateChecker` checks the goals and the `simulate` block:
its settings and sweeps. The names and expressions in them go through `ExpressionChecker`.
"""

from __future__ import annotations

from .. import builtins
from .. import syntax as ast
from ...diagnostics import did_you_mean
from .check_names import CONST, DYNAMIC, STATIC, VAR, CheckContext, ExpressionChecker
from ..program import UnknownName, kind_word, lookup
from ..units import DimensionChecker


class StatementChecker:
    """The statements of a component's body, and of the `for`s and `initial`s in it."""

    def __init__(self, ctx: CheckContext, expressions: ExpressionChecker):
        self.ctx, self.expressions = ctx, expressions
        self.program, self.ctype, self.reporter = ctx.program, ctx.ctype, ctx.reporter
        self.whens = WhenChecker(ctx, expressions)
        self.dimensions = DimensionChecker(self._unit_of, ctx.reporter, self._constant)
        self.in_initial = False

    def check(self) -> None:
        c = self.ctype
        for stmt in c.equations + c.inits + c.relations + c.asserts + c.tears + c.state_hints \
                + c.connects + c.loops + c.initials + c.whens:
            if self.ctx.owned(stmt):
                self.statement(stmt)

    def statement(self, stmt) -> None:
        """A statement of behaviour, in a component or in a `for`."""
        if isinstance(stmt, ast.Equation):
            self._equation(stmt)
        elif isinstance(stmt, ast.Init):
            found = self.expressions.name(stmt.target, VAR, "`init`")
            if found is not None and getattr(found.decl, "discrete", False):
                self.reporter.error(
                    f"`{stmt.target.dotted}` is a `discrete` variable: its start value is "
                    f"given where it is declared (`discrete {stmt.target.parts[-1]} = ...;`), "
                    "not with `init`", stmt.span,
                    notes=[("declared here", found.decl.span)])
            self.expressions.expr(stmt.value, DYNAMIC, "an `init` value", allow_time=False)
        elif isinstance(stmt, ast.Relation):
            self._relation(stmt)
        elif isinstance(stmt, ast.Assert):
            self.expressions.expr(stmt.cond, DYNAMIC, "an assertion")
        elif isinstance(stmt, ast.Tear):
            for n in stmt.names:
                self.expressions.name(n, VAR, "`tear`")
        elif isinstance(stmt, ast.StateHint):
            for n in stmt.names:
                self.expressions.name(n, VAR, "`state`")
        elif isinstance(stmt, ast.Connect):
            self._connect(stmt)
        elif isinstance(stmt, ast.For):
            self._loop(stmt)
        elif isinstance(stmt, ast.When):
            self.whens.check(stmt)
        elif isinstance(stmt, ast.Initial):
            if self.ctx.indices or self.in_initial:
                self.reporter.error("`initial` cannot stand inside `for` or `initial`; put the "
                                    "`for` inside `initial { ... }`", stmt.span)
                return
            self.in_initial = True
            try:
                for inner in stmt.body:
                    if isinstance(inner, (ast.Equation, ast.For)):
                        self.statement(inner)
                    else:
                        self.reporter.error(
                            "`initial { ... }` holds equations (and `for` loops of them) that "
                            "hold at the start", inner.span)
            finally:
                self.in_initial = False
        else:
            what = {ast.Param: "a `param`", ast.Const: "a `const`", ast.Var: "a `var`",
                    ast.Pole: "a `pole`", ast.Instance: "an instance", ast.FnDecl: "a `fn`",
                    ast.Goal: "a `goal`", ast.Simulate: "a `simulate` block"}[type(stmt)]
            self.reporter.error(
                f"{what} cannot stand inside `for`: declare it before the loop (arrays are "
                "declared with a size: `var x[N];`)", stmt.span)

    def _loop(self, loop: ast.For) -> None:
        if self.in_initial:
            for stmt in loop.body:
                if not isinstance(stmt, (ast.Equation, ast.For)):
                    self.reporter.error(
                        "`initial { ... }` holds equations (and `for` loops of them) that hold "
                        "at the start", stmt.span)
        for bound in (loop.lo, loop.hi):
            self.expressions.expr(bound, CONST, "the range of `for`", allow_time=False)
        if loop.index in self.ctx.indices:
            self.reporter.error(f"`{loop.index}` is already the index of an enclosing `for`; "
                                "choose another name", loop.index_span)
        elif self.ctype.member(loop.index) is not None:
            self.reporter.error(f"the index `{loop.index}` hides a name of `{self.ctype.short}`;"
                                " choose another name", loop.index_span)
        outer = self.ctx.indices
        self.ctx.indices = outer | {loop.index}
        try:
            for stmt in loop.body:
                self.statement(stmt)
        finally:
            self.ctx.indices = outer

    def _pole(self, e) -> ast.Pole | None:
        if isinstance(e, ast.Path):
            try:
                found = lookup(self.program, self.ctype, e)
            except UnknownName:
                return None
            if found.kind == "pole":
                return found.decl
        return None

    def _equation(self, eq: ast.Equation) -> None:
        left, right = self._pole(eq.lhs), self._pole(eq.rhs)
        if left is not None and right is not None:
            self.expressions.indexing(eq.lhs, False, self.ctx.indices)
            self.expressions.indexing(eq.rhs, False, self.ctx.indices)
            if left.has_flow or right.has_flow:
                flowing = eq.lhs if left.has_flow else eq.rhs
                self.reporter.error(
                    f"`{flowing.dotted}` has `flow` members, which sum at a node rather than "
                    f"being equal: join the poles with `connect({eq.lhs.dotted}, "
                    f"{eq.rhs.dotted});`", eq.span)
            elif len(left.members) != len(right.members):
                self.reporter.error(
                    f"the poles of this equation have different lengths: `{eq.lhs.dotted}` has "
                    f"{len(left.members)} variables, `{eq.rhs.dotted}` has {len(right.members)}",
                    eq.span,
                    notes=[(f"`{eq.lhs.dotted}` is declared here", left.span),
                           (f"`{eq.rhs.dotted}` is declared here", right.span)],
                )
            return
        if left is not None or right is not None:
            side = eq.lhs if left is not None else eq.rhs
            self.reporter.error(
                f"`{side.dotted}` is a pole; a pole can only be equated with another pole",
                side.span,
            )
            return
        where = "a discrete equation" if self._discrete(eq.lhs) else "an equation"
        self.expressions.expr(eq.lhs, DYNAMIC, where)
        self.expressions.expr(eq.rhs, DYNAMIC, where)
        self._keeps_itself(eq)
        self.dimensions.equation(eq)

    def _discrete(self, lhs) -> bool:
        """Whether an equation of this left-hand side is a discrete equation: its left-hand
        side a discrete variable, as a plain name."""
        if not isinstance(lhs, ast.Path):
            return False
        try:
            found = lookup(self.program, self.ctype, lhs)
        except UnknownName:
            return False
        return found.kind == "var" and found.decl.discrete

    def _keeps_itself(self, eq: ast.Equation) -> None:
        """`y = if c then a else y`: in one branch the equation says nothing of y. A value kept
        between switchings is a `discrete` variable that `when`s change."""
        for side, other in ((eq.lhs, eq.rhs), (eq.rhs, eq.lhs)):
            if not isinstance(side, ast.Path):
                continue
            stack = [other]
            while stack:
                node = stack.pop()
                if isinstance(node, ast.IfExpr):
                    for branch in (node.then, node.else_):
                        if isinstance(branch, ast.Path) and branch.dotted == side.dotted:
                            self.reporter.error(
                                f"in one branch this equation says only `{side.dotted} = "
                                f"{side.dotted}`, which leaves it undetermined: a value kept "
                                "between switchings is a `discrete` variable changed by "
                                f"`when`s (`discrete {side.dotted} = ...;` and `when ... "
                                f"{{ {side.dotted} := ...; }}`)", branch.span)
                            return
                        stack.append(branch)

    def _connect(self, stmt: ast.Connect) -> None:
        """Each argument is a pole of this component or of one of its instances; the poles
        agree in length and in where their flows are (units are compared when flattening)."""
        poles = []
        for path in stmt.poles:
            pole = self._pole(path)
            if pole is None:
                if self.ctx.kind(path) is None:
                    self.expressions.name(path, frozenset({"pole"}), "`connect`")
                else:
                    self.reporter.error(
                        f"`{path.dotted}` is a {kind_word(self.ctx.kind(path))}; `connect` joins "
                        "poles", path.span)
                continue
            if len(path.parts) > 2:
                self.reporter.error(
                    f"`{path.dotted}` is a pole inside `{path.parts[0]}`; `connect` joins the "
                    f"poles of this component and of its direct instances: give the type of "
                    f"`{path.parts[0]}` a pole for it", path.span)
                continue
            if self.expressions.indexing(path, False, self.ctx.indices):
                poles.append((path, pole))
        for path, pole in poles[1:]:
            first, first_pole = poles[0]
            if len(pole.members) != len(first_pole.members):
                self.reporter.error(
                    f"the poles of this `connect` have different lengths: `{first.dotted}` has "
                    f"{len(first_pole.members)} members, `{path.dotted}` has "
                    f"{len(pole.members)}", path.span,
                    notes=[(f"`{first.dotted}` is declared here", first_pole.span),
                           (f"`{path.dotted}` is declared here", pole.span)])
            elif any(pole.is_flow(k) != first_pole.is_flow(k) for k in range(len(pole.members))):
                k = next(k for k in range(len(pole.members))
                         if pole.is_flow(k) != first_pole.is_flow(k))
                flowing, other = (path, first) if pole.is_flow(k) else (first, path)
                self.reporter.error(
                    f"the poles of this `connect` differ at member {k + 1}: it is a `flow` in "
                    f"`{flowing.dotted}` but not in `{other.dotted}`", path.span,
                    notes=[(f"`{first.dotted}` is declared here", first_pole.span),
                           (f"`{path.dotted}` is declared here", pole.span)])

    def _relation(self, rel: ast.Relation) -> None:
        if len(rel.function.parts) < 2:
            self.reporter.error(
                f"a host function is written `{{module.func}}`, not `{{{rel.function.dotted}}}`",
                rel.function.span,
            )
        for sub in rel.subtasks:
            for p in sub.inputs + sub.outputs:
                self.expressions.name(p, VAR, "a subtask")
        for p in rel.inputs:
            self.expressions.name(p, DYNAMIC, "a relation's input")
        for p in rel.outputs:
            self.expressions.name(p, VAR, "a relation's output")

    def _constant(self, e) -> bool:
        """Whether `e` names constants alone (so its value is known when compiling)."""
        for part in ast.walk(e):
            if isinstance(part, ast.Path):
                try:
                    if lookup(self.program, self.ctype, part).kind != "const":
                        return False
                except UnknownName:
                    return False
            elif isinstance(part, (ast.Time, ast.Call, ast.Der)):
                return False
        return True

    def _unit_of(self, path: ast.Path):
        try:
            found = lookup(self.program, self.ctype, path)
        except UnknownName:
            return None
        if found.kind in ("param", "const", "var"):
            return self.program.dim(found.decl)
        return None


class WhenChecker:
    """A `when`: its condition, and the changes its body makes."""

    def __init__(self, ctx: CheckContext, expressions: ExpressionChecker):
        self.ctx, self.expressions = ctx, expressions
        self.ctype, self.reporter = ctx.ctype, ctx.reporter

    def check(self, when: ast.When) -> None:
        for branch in (when,) + when.elsewhen:
            self._branch(branch)

    def _branch(self, when: ast.When) -> None:
        conds = when.cond.items if isinstance(when.cond, ast.CondList) else (when.cond,)
        for cond in conds:
            if isinstance(cond, ast.Call) and cond.func == "sample":
                for arg in cond.args:
                    self.expressions.expr(arg, STATIC, "`sample(t0, dt)`", allow_time=False)
            else:
                self.expressions.expr(cond, DYNAMIC, "a `when` condition")
            self._equality_of_continuous(cond)
        changed: dict[str, ast.Path] = {}
        for action in when.body:
            if action.kind == "terminate":
                continue
            before = changed.setdefault(action.target.dotted, action.target)
            if before is not action.target:
                self.reporter.error(
                    f"`{action.target.dotted}` is changed twice in this `when`; one body "
                    "changes a variable once (the first would be lost)", action.target.span,
                    notes=[("changed first here", before.span)])
            found = self.expressions.name(action.target, VAR, f"`{action.kind}`"
                                          if action.kind == "reinit" else "`:=`")
            decl = found.decl if found is not None else None
            if action.kind == "assign" and decl is not None and not decl.discrete:
                self.reporter.error(
                    f"`{action.target.dotted}` is no `discrete` variable: `:=` changes only "
                    "those (declare it `discrete`, or change a state with `reinit`)",
                    action.target.span)
            if action.kind == "reinit" and decl is not None and decl.discrete:
                self.reporter.error(
                    f"`{action.target.dotted}` is a `discrete` variable: change it with "
                    f"`{action.target.dotted} := ...;`", action.target.span)
            self.expressions.expr(action.value, DYNAMIC, "a `when` body")

    def _equality_of_continuous(self, cond) -> None:
        """`when time == 0.5`: a continuous quantity is never exactly equal to a value at an
        instant the integrator sees; the `when` would never fire."""
        if isinstance(cond, ast.Binary) and cond.op in ("and", "or"):
            self._equality_of_continuous(cond.left)
            self._equality_of_continuous(cond.right)
            return
        if not (isinstance(cond, ast.Binary) and cond.op == "=="):
            return
        for node in ast.walk(cond):
            continuous = isinstance(node, ast.Time) or (
                isinstance(node, ast.Path) and self._is_continuous(node))
            if continuous:
                what = "`time`" if isinstance(node, ast.Time) else f"`{node.dotted}`"
                self.reporter.warning(
                    f"an equality of a continuous quantity ({what}) is never seen true at an "
                    "instant: this `when` never fires; compare with `>=` or `<=`", cond.span)
                return

    def _is_continuous(self, path: ast.Path) -> bool:
        found = self.ctype.member(path.dotted) if len(path.parts) == 1 else None
        return found is not None and found[0] == "var" and not found[1].discrete


class SimulateChecker:
    """The goals and the `simulate` block: its settings and its sweeps."""

    def __init__(self, ctx: CheckContext, expressions: ExpressionChecker):
        self.ctx, self.expressions = ctx, expressions
        self.reporter = ctx.reporter

    def check(self) -> None:
        c = self.ctx.ctype
        for goal in c.goals:
            if self.ctx.owned(goal):
                self.goal(goal.inputs, goal.outputs)
        if c.simulate is not None and self.ctx.owned(c.simulate):
            self.simulate(c.simulate)

    def goal(self, inputs, outputs) -> None:
        for p in inputs:
            self.expressions.name(p, frozenset({"param", "var"}), "a goal input")
        for p in outputs:
            self.expressions.name(p, frozenset({"param", "const", "var"}), "a goal output")

    def simulate(self, sim: ast.Simulate) -> None:
        seen: dict[str, ast.Setting] = {}
        for s in sim.settings:
            if s.name not in builtins.SETTINGS:
                self.reporter.error(
                    f"unknown setting `{s.name}`" + did_you_mean(s.name, builtins.SETTINGS),
                    s.span,
                )
                continue
            if s.name in seen:
                self.reporter.error(f"`{s.name}` is set twice", s.span,
                                    notes=[("first set here", seen[s.name].span)])
            seen[s.name] = s
            self._setting(s)
        if "stop" not in seen:
            self.reporter.error("the `simulate` block needs a `stop` time (`stop = ...;`)", sim.span)
        method = seen.get("method")
        if method is not None and isinstance(method.value, ast.Path) \
                and method.value.dotted in builtins.FIXED_STEP_METHODS and "step" not in seen:
            self.reporter.error(
                f"method `{method.value.dotted}` has a fixed step: give it with `step = ...;`",
                method.span,
            )
        targets: dict[str, ast.Sweep] = {}
        for sw in sim.sweeps:
            self._sweep(sw, targets)

    def _setting(self, s: ast.Setting) -> None:
        value = s.value
        if s.name == "events":
            if not isinstance(value, ast.Bool):
                self.reporter.error("`events` is `true` or `false`", s.span)
            return
        if s.name in ("method", "init", "backend"):
            choices = {"method": builtins.METHODS, "init": builtins.INIT_MODES,
                       "backend": builtins.BACKENDS}[s.name]
            if not (isinstance(value, ast.Path) and len(value.parts) == 1
                    and value.parts[0] in choices):
                shown = value.dotted if isinstance(value, ast.Path) else "this"
                self.reporter.error(
                    f"`{s.name}` is one of {', '.join(f'`{c}`' for c in choices)}, not `{shown}`"
                    + (did_you_mean(shown, choices) if isinstance(value, ast.Path) else ""),
                    value.span if not isinstance(value, tuple) else s.span,
                )
            return
        if s.name == "record":
            items = value if isinstance(value, tuple) else (value,)
            if not isinstance(value, tuple) and not isinstance(value, (ast.Path, ast.Der)):
                self.reporter.error("`record` is a parenthesised list of variables: `(a, b.c)`",
                                    s.span)
                return
            for item in items:
                if isinstance(item, ast.Der) and isinstance(item.arg, ast.Path):
                    self.expressions.name(item.arg, VAR, "`der`")
                elif isinstance(item, ast.Path):
                    self.expressions.name(item, DYNAMIC, "`record`")
                else:
                    self.reporter.error(
                        "`record` lists variables (or `der(x)`), not expressions", item.span
                    )
            return
        if isinstance(value, tuple):
            self.reporter.error(f"`{s.name}` takes one value, not a list", s.span)
            return
        self.expressions.expr(value, STATIC, f"the `{s.name}` setting", allow_time=False)

    def _sweep(self, sw: ast.Sweep, targets: dict) -> None:
        found = self.expressions.name(sw.target, frozenset({"param", "const", "var"}), "a sweep")
        if found is not None and found.kind == "const":
            self.reporter.error(
                f"`{sw.target.dotted}` is a constant, fixed when compiling; it cannot be swept "
                "(declare it as a `param`)",
                sw.target.span,
            )
        elif found is not None and found.kind == "var":
            self.reporter.error(
                f"`{sw.target.dotted}` is a variable; only parameters can be swept",
                sw.target.span,
            )
        if sw.target.dotted in targets:
            self.reporter.error(f"`{sw.target.dotted}` is swept twice", sw.span,
                                notes=[("first swept here", targets[sw.target.dotted].span)])
        targets[sw.target.dotted] = sw
        if sw.kind != "list":
            expected = builtins.SWEEP_KINDS.get(sw.kind)
            if expected is None:
                self.reporter.error(
                    f"unknown sweep `{sw.kind}`; a sweep is a list `[a, b]`, `linspace(a, b, n)`, "
                    "`normal(mean, sd, n)` or `uniform(lo, hi, n)`",
                    sw.span,
                )
                return
            if len(sw.args) != expected:
                self.reporter.error(
                    f"`{sw.kind}` takes {expected} arguments, but {len(sw.args)} were given",
                    sw.span,
                )
                return
            count = sw.args[-1]
            if isinstance(count, ast.Number) and (count.value < 1 or not count.value.is_integer()):
                self.reporter.error(
                    f"the number of samples must be a whole number of at least 1, not `{count.text}`",
                    count.span,
                )
        for a in sw.args:
            self.expressions.expr(a, STATIC, "a sweep", allow_time=False)
