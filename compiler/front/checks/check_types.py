"""The types of expressions: Real, Integer and Boolean (language version 3).

A number without a point or an exponent is an Integer; `true`, `false`, relations and `and or
not` are Booleans. An Integer converts to Real silently where a Real is expected, never the
other way; a Boolean is never a number, nor a number a Boolean: each mix-up is an error at its
place. `TypeChecker` walks what `check_names` checked (so a name that names nothing is skipped
here: it was reported there) and reports each mix-up once.
"""

from __future__ import annotations

from .. import builtins
from .. import syntax as ast
from ...diagnostics import source_text
from ..program import UnknownName, lookup
from .check_names import CheckContext

REAL, INTEGER, BOOLEAN = "Real", "Integer", "Boolean"

# functions of numbers whose value is an Integer where every argument is one
_KEEPS_INTEGER = ("abs", "min", "max", "div", "mod")
_RELATIONS = ("<", "<=", ">", ">=")


def is_number(kind: str | None) -> bool:
    return kind in (REAL, INTEGER)


class TypeChecker:
    """The types of a component type's expressions, where each stands."""

    def __init__(self, ctx: CheckContext):
        self.ctx = ctx
        self.program, self.ctype, self.reporter = ctx.program, ctx.ctype, ctx.reporter
        self.consts: dict[str, str] = {}
        # the kind of a function's value by the kinds of its arguments, found once each: a
        # body that calls another function twice would otherwise be typed 2^depth times
        self.function_kinds: dict[tuple, str | None] = {}

    # ---- statements ------------------------------------------------------------------------

    def check(self) -> None:
        c = self.ctype
        for p in c.params.values():
            if self.ctx.owned(p) and p.default is not None:
                items = p.default.items if isinstance(p.default, ast.ArrayLit) else (p.default,)
                for item in items:
                    self.value(item, p.type, f"`{p.name}`")
        for k in c.consts.values():
            if self.ctx.owned(k) and k.type is not None:
                self.value(k.value, k.type, f"`{k.name}`")
        for v in c.vars.values():
            if self.ctx.owned(v) and v.discrete and v.start is not None:
                self.value(v.start, v.type, f"`{v.name}`")
        for stmt in c.equations + c.inits + c.asserts + c.loops + c.initials + c.whens:
            if self.ctx.owned(stmt):
                self.statement(stmt, {})

    def statement(self, stmt, indices: dict[str, str]) -> None:
        if isinstance(stmt, ast.Equation):
            self.equation(stmt, indices)
        elif isinstance(stmt, ast.Init):
            self.number(stmt.value, indices)
        elif isinstance(stmt, ast.Assert):
            self.boolean(stmt.cond, indices, "an assertion")
        elif isinstance(stmt, ast.For):
            inner = {**indices, stmt.index: INTEGER}
            for s in stmt.body:
                self.statement(s, inner)
        elif isinstance(stmt, ast.Initial):
            for s in stmt.body:
                self.statement(s, indices)
        elif isinstance(stmt, ast.When):
            for branch in (stmt,) + stmt.elsewhen:
                self.when(branch, indices)

    def equation(self, eq: ast.Equation, indices) -> None:
        target = self.discrete_target(eq.lhs)
        if target is not None:  # a discrete equation: its value is of the variable's type
            self.value(eq.rhs, target.type, f"`{eq.lhs.dotted}`", indices)
            return
        self.number(eq.lhs, indices)
        self.number(eq.rhs, indices)

    def when(self, when: ast.When, indices) -> None:
        conds = when.cond.items if isinstance(when.cond, ast.CondList) else (when.cond,)
        for cond in conds:
            if isinstance(cond, ast.Call) and cond.func == "sample":
                for arg in cond.args:
                    self.number(arg, indices)
            else:
                self.boolean(cond, indices, "a `when` condition")
        for action in when.body:
            if action.kind == "assign":
                decl = self.var(action.target)
                kind = decl.type if decl is not None and decl.discrete else REAL
                self.value(action.value, kind, f"`{action.target.dotted}`", indices)
            elif action.kind == "reinit":
                self.number(action.value, indices)

    def discrete_target(self, lhs) -> ast.Var | None:
        """The discrete variable an equation defines (its left-hand side, a plain name)."""
        if not isinstance(lhs, ast.Path):
            return None
        decl = self.var(lhs)
        return decl if decl is not None and decl.discrete else None

    def var(self, path: ast.Path) -> ast.Var | None:
        try:
            found = lookup(self.program, self.ctype, path)
        except UnknownName:
            return None
        return found.decl if found.kind == "var" else None

    # ---- what a place expects --------------------------------------------------------------

    def value(self, e, kind: str, what: str, indices=None) -> None:
        """`e` as the value of a variable or parameter of type `kind` (`what` names it)."""
        got = self.type_of(e, indices or {})
        if got is None:
            return
        if kind == BOOLEAN and got != BOOLEAN:
            self.reporter.error(f"a number where a Boolean is expected: {what} is a Boolean, "
                                f"and `{_text(e)}` is {_article(got)}; compare it "
                                f"(`{_text(e)} > 0`)", e.span)
        elif kind != BOOLEAN and got == BOOLEAN:
            self.reporter.error(_boolean_as_number(e), e.span)
        elif kind == INTEGER and got == REAL:
            self.reporter.error(f"{what} is an Integer, and `{_text(e)}` is a Real: "
                                f"convert it with `integer({_text(e)})` (the largest "
                                "Integer not above it)", e.span)

    def number(self, e, indices) -> str | None:
        got = self.type_of(e, indices)
        if got == BOOLEAN:
            self.reporter.error(_boolean_as_number(e), e.span)
            return None
        return got

    def boolean(self, e, indices, where: str) -> None:
        got = self.type_of(e, indices)
        if got is not None and got != BOOLEAN:
            self.reporter.error(f"a number where a Boolean is expected: {where} takes a "
                                f"Boolean, and `{_text(e)}` is {_article(got)}; compare "
                                f"it (`{_text(e)} > 0`)", e.span)

    # ---- the type of an expression ---------------------------------------------------------

    def type_of(self, e, indices: dict[str, str], locals_: dict[str, str] | None = None):
        """Real, Integer or Boolean; None where it is not known (an error reported there or
        by the name checks)."""
        locals_ = locals_ or {}
        if isinstance(e, ast.Number):
            return REAL if any(c in e.text for c in ".eE") else INTEGER
        if isinstance(e, ast.Bool):
            return BOOLEAN
        if isinstance(e, (ast.Time, ast.Der)):
            return REAL
        if isinstance(e, ast.Path):
            return self.path_type(e, indices, locals_)
        if isinstance(e, ast.Unary):
            inner = self.type_of(e.operand, indices, locals_)
            if e.op == "not":
                return self.want_boolean(e.operand, inner, "`not`")
            return self.want_number(e.operand, inner)
        if isinstance(e, ast.Binary):
            return self.binary(e, indices, locals_)
        if isinstance(e, ast.IfExpr):
            cond = self.type_of(e.cond, indices, locals_)
            self.want_boolean(e.cond, cond, "the condition of an `if`")
            then = self.type_of(e.then, indices, locals_)
            other = self.type_of(e.else_, indices, locals_)
            if then is None or other is None:
                return None
            if (then == BOOLEAN) != (other == BOOLEAN):
                self.reporter.error(
                    f"the branches of this `if` differ: `{_text(e.then)}` is "
                    f"{_article(then)}, `{_text(e.else_)}` {_article(other)}; both are "
                    "Booleans or both numbers", e.else_.span)
                return None
            return BOOLEAN if then == BOOLEAN else INTEGER if then == other == INTEGER else REAL
        if isinstance(e, ast.Reduction):
            inner = {**locals_, e.index: INTEGER}
            body = self.want_number(e.body, self.type_of(e.body, indices, inner))
            return body
        if isinstance(e, ast.Call):
            return self.call(e, indices, locals_)
        return None  # an array literal, a string: checked where they stand

    def path_type(self, e: ast.Path, indices, locals_) -> str | None:
        if len(e.parts) == 1 and not e.is_indexed:
            name = e.parts[0]
            if name in locals_:
                return locals_[name]
            if name in indices or name in self.ctx.indices:
                return INTEGER
        try:
            found = lookup(self.program, self.ctype, e)
        except UnknownName:
            return REAL if len(e.parts) == 1 and e.parts[0] in builtins.CONSTANTS else None
        if found.kind == "param":
            return found.decl.type
        if found.kind == "var":
            return found.decl.type if found.decl.discrete else REAL
        if found.kind == "const" and found.decl.type is not None:
            return found.decl.type
        if found.kind == "const":
            key = f"{found.owner.name}.{found.decl.name}"
            if key not in self.consts:
                self.consts[key] = REAL  # while its own value is looked at: no loop
                self.consts[key] = TypeChecker(
                    CheckContext(self.program, found.owner, {}, _Quiet())).type_of(
                        found.decl.value, {}) or REAL
            return self.consts[key]
        return None

    def binary(self, e: ast.Binary, indices, locals_) -> str | None:
        left = self.type_of(e.left, indices, locals_)
        right = self.type_of(e.right, indices, locals_)
        if e.op in ("and", "or"):
            self.want_boolean(e.left, left, f"`{e.op}`")
            self.want_boolean(e.right, right, f"`{e.op}`")
            return BOOLEAN
        if e.op in ("==", "!="):
            if left is not None and right is not None and (left == BOOLEAN) != (right == BOOLEAN):
                number = e.right if left == BOOLEAN else e.left
                self.reporter.error(
                    f"`{e.op}` compares a Boolean with a number: `{_text(number)}` is "
                    f"{_article(right if left == BOOLEAN else left)}", number.span)
            return BOOLEAN
        left, right = self.want_number(e.left, left), self.want_number(e.right, right)
        if e.op in _RELATIONS:
            return BOOLEAN
        if left is None or right is None:
            return None
        if e.op in ("+", "-", "*") and left == right == INTEGER:
            return INTEGER
        return REAL

    def call(self, e: ast.Call, indices, locals_) -> str | None:
        fn = self.ctype.functions.get(e.func)
        args = [self.type_of(a, indices, locals_) if not isinstance(a, (ast.ArrayLit,
                                                                        ast.StringLit))
                else REAL for a in e.args]
        if fn is not None:
            if len(fn.params) != len(args):
                return None
            key = (e.func, tuple(args))
            if key not in self.function_kinds:
                self.function_kinds[key] = None  # a recursion (an error elsewhere) ends here
                self.function_kinds[key] = self.type_of(fn.body, {}, dict(zip(fn.params, args)))
            return self.function_kinds[key]
        if e.func == "initial":
            return BOOLEAN
        if e.func in ("pre", "edge", "change"):
            arg = e.args[0] if e.args else None
            if arg is None:
                return None
            if e.func == "edge":
                self.want_boolean(arg, args[0], "`edge`")
                return BOOLEAN
            return BOOLEAN if e.func == "change" else args[0]
        if e.func == "noEvent":
            return args[0] if args else None
        if e.func == "sample":
            return BOOLEAN
        numbers = [self.want_number(a, k) for a, k in zip(e.args, args)]
        if e.func == "integer":
            return INTEGER
        if e.func in _KEEPS_INTEGER and numbers and all(k == INTEGER for k in numbers):
            return INTEGER
        return REAL

    def want_number(self, e, kind):
        if kind == BOOLEAN:
            self.reporter.error(_boolean_as_number(e), e.span)
            return None
        return kind

    def want_boolean(self, e, kind, where: str):
        if kind is not None and kind != BOOLEAN:
            message = (f"a number where a Boolean is expected: {where} takes a Boolean, and "
                       f"`{_text(e)}` is {_article(kind)}")
            if where == "the condition of an `if`":
                message += f"; compare it (`if {_text(e)} > 0 then ...`)"
            self.reporter.error(message, e.span)
        return BOOLEAN


def _text(e) -> str:
    """An expression as written (as the language writes it where the text is not at hand)."""
    return source_text(e.span) or ast.text_of(e)


def _boolean_as_number(e) -> str:
    text = _text(e)
    return (f"a Boolean where a number is expected: `{text}` is a Boolean; write "
            f"`(if {text} then 1 else 0)` for a number")


def _article(kind: str) -> str:
    return {REAL: "a Real", INTEGER: "an Integer", BOOLEAN: "a Boolean"}[kind]


class _Quiet:
    """A reporter that keeps nothing: a constant's type is looked at where it is declared."""

    def error(self, *args, **kwargs) -> None:
        pass

    warning = error
