"""The abstract syntax tree of a .spec file: frozen dataclasses, each node with its span.

Nothing here is resolved: a `Path` is just the dotted name as written.
"""

from __future__ import annotations

from dataclasses import dataclass

from .diagnostics import Span

# ---- expressions ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Number:
    value: float
    text: str
    span: Span


@dataclass(frozen=True)
class Path:
    parts: tuple[str, ...]
    span: Span

    @property
    def dotted(self) -> str:
        return ".".join(self.parts)


@dataclass(frozen=True)
class Time:
    span: Span


@dataclass(frozen=True)
class Call:
    func: str
    args: tuple["Expr", ...]
    span: Span


@dataclass(frozen=True)
class Der:
    arg: "Expr"
    span: Span


@dataclass(frozen=True)
class Unary:
    op: str  # "-" or "not"
    operand: "Expr"
    span: Span


@dataclass(frozen=True)
class Binary:
    op: str  # + - * / ^ == != < <= > >= and or
    left: "Expr"
    right: "Expr"
    span: Span


@dataclass(frozen=True)
class IfExpr:
    cond: "Expr"
    then: "Expr"
    else_: "Expr"
    span: Span


Expr = Number | Path | Time | Call | Der | Unary | Binary | IfExpr


def children(e) -> tuple:
    """The subexpressions of an expression node."""
    if isinstance(e, Call):
        return e.args
    if isinstance(e, Der):
        return (e.arg,)
    if isinstance(e, Unary):
        return (e.operand,)
    if isinstance(e, Binary):
        return (e.left, e.right)
    if isinstance(e, IfExpr):
        return (e.cond, e.then, e.else_)
    return ()


def walk(e):
    """Every node of an expression, without recursion."""
    stack = [e]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(children(node))

# ---- units ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class UnitName:
    name: str
    span: Span


@dataclass(frozen=True)
class UnitNumber:
    text: str
    span: Span


@dataclass(frozen=True)
class UnitBinary:
    op: str  # "*" or "/"
    left: "UnitExpr"
    right: "UnitExpr"
    span: Span


@dataclass(frozen=True)
class UnitPower:
    base: "UnitExpr"
    exponent: int
    span: Span


UnitExpr = UnitName | UnitNumber | UnitBinary | UnitPower


@dataclass(frozen=True)
class Unit:
    expr: UnitExpr
    text: str  # as written between the brackets
    span: Span


# ---- statements -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Param:
    name: str
    default: Expr | None
    unit: Unit | None
    doc: str
    span: Span


@dataclass(frozen=True)
class Const:
    name: str
    value: Expr
    unit: Unit | None
    doc: str
    span: Span


@dataclass(frozen=True)
class Var:
    name: str
    unit: Unit | None
    doc: str
    span: Span


@dataclass(frozen=True)
class Pole:
    name: str
    members: tuple[Path, ...]
    doc: str
    span: Span


@dataclass(frozen=True)
class Modifier:
    target: Path
    value: Expr
    span: Span


@dataclass(frozen=True)
class Instance:
    type_name: str
    type_span: Span
    name: str
    modifiers: tuple[Modifier, ...]
    doc: str
    span: Span


@dataclass(frozen=True)
class Equation:
    lhs: Expr
    rhs: Expr
    span: Span


@dataclass(frozen=True)
class Init:
    target: Path
    value: Expr
    span: Span


@dataclass(frozen=True)
class Subtask:
    inputs: tuple[Path, ...]
    outputs: tuple[Path, ...]
    span: Span


@dataclass(frozen=True)
class Relation:
    subtasks: tuple[Subtask, ...]
    inputs: tuple[Path, ...]
    outputs: tuple[Path, ...]
    function: Path  # module.func, as written
    scalar: bool
    doc: str
    span: Span

    @property
    def module(self) -> str:
        return ".".join(self.function.parts[:-1])

    @property
    def func(self) -> str:
        return self.function.parts[-1]


@dataclass(frozen=True)
class FnDecl:
    name: str
    params: tuple[str, ...]
    body: Expr
    doc: str
    span: Span


@dataclass(frozen=True)
class Assert:
    cond: Expr
    message: str
    span: Span


@dataclass(frozen=True)
class Goal:
    inputs: tuple[Path, ...]
    outputs: tuple[Path, ...]
    span: Span


@dataclass(frozen=True)
class Tear:
    names: tuple[Path, ...]
    span: Span


@dataclass(frozen=True)
class Setting:
    name: str
    value: Expr | tuple[Expr, ...]  # a tuple only for a parenthesised list, as in `record`
    span: Span


@dataclass(frozen=True)
class Sweep:
    target: Path
    kind: str  # "list", "linspace", "normal", "uniform" (or an unknown name, reported later)
    args: tuple[Expr, ...]
    span: Span


@dataclass(frozen=True)
class Simulate:
    settings: tuple[Setting, ...]
    sweeps: tuple[Sweep, ...]
    span: Span


Statement = (
    Param | Const | Var | Pole | Instance | Equation | Init | Relation | FnDecl | Assert | Goal
    | Tear | Simulate
)


@dataclass(frozen=True)
class Component:
    name: str
    extends: str | None
    extends_span: Span | None
    body: tuple[Statement, ...]
    doc: str
    span: Span


@dataclass(frozen=True)
class Import:
    path: str
    span: Span


@dataclass(frozen=True)
class SpecFile:
    path: str
    imports: tuple[Import, ...]
    functions: tuple[FnDecl, ...]
    components: tuple[Component, ...]
