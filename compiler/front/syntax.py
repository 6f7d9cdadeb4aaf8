"""The abstract syntax tree of a .spec file: frozen dataclasses, each node with its span.

Nothing here is resolved: a `Path` is just the dotted name as written.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..diagnostics import Diagnostic, Span

# ---- expressions ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Number:
    value: float
    text: str
    span: Span


@dataclass(frozen=True)
class Bool:
    """`true` or `false`."""

    value: bool
    span: Span


@dataclass(frozen=True)
class Path:
    """A dotted name as written, `a.b[i + 1].c`: each part may carry an index expression
    (`indices` is empty, or one entry a part, None where the part has no index)."""

    parts: tuple[str, ...]
    span: Span
    indices: tuple["Expr | None", ...] = ()

    @property
    def dotted(self) -> str:
        if not self.indices:
            return ".".join(self.parts)
        return ".".join(part if index is None else f"{part}[{text_of(index)}]"
                        for part, index in zip(self.parts, self.indices))

    @property
    def is_indexed(self) -> bool:
        return any(i is not None for i in self.indices)

    def index(self, k: int) -> "Expr | None":
        return self.indices[k] if self.indices else None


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


@dataclass(frozen=True)
class ArrayLit:
    """`[a, b, c]`: where an array value may stand (a default, an instance value, an argument)."""

    items: tuple["Expr", ...]
    span: Span


@dataclass(frozen=True)
class StringLit:
    """A string as an argument (the file and column of `table`)."""

    value: str
    span: Span


@dataclass(frozen=True)
class Reduction:
    """`sum(body for index in lo:hi)`, likewise prod, min, max."""

    op: str
    body: "Expr"
    index: str
    lo: "Expr"
    hi: "Expr"
    span: Span


@dataclass(frozen=True)
class CondList:
    """`{c1, c2, ...}`, the conditions of a `when` that fires when any of them turns true."""

    items: tuple["Expr", ...]
    span: Span


Expr = (Number | Bool | Path | Time | Call | Der | Unary | Binary | IfExpr | ArrayLit | StringLit
        | Reduction | CondList)


def children(e) -> tuple:
    """The subexpressions of an expression node (index expressions of paths included)."""
    if isinstance(e, Path):
        return tuple(i for i in e.indices if i is not None)
    if isinstance(e, Call):
        return e.args
    if isinstance(e, (ArrayLit, CondList)):
        return e.items
    if isinstance(e, Reduction):
        return (e.body, e.lo, e.hi)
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


_TEXT_PRECEDENCE = {"or": 1, "and": 2, "==": 4, "!=": 4, "<": 4, "<=": 4, ">": 4, ">=": 4,
                    "+": 5, "-": 5, "*": 6, "/": 6, "^": 8}


def text_of(e, outer: int = 0) -> str:
    """An expression written back as the language writes it (for messages and names)."""
    if isinstance(e, Number):
        return str(int(e.value)) if e.value.is_integer() and "e" not in e.text.lower() else e.text
    if isinstance(e, Path):
        return e.dotted
    if isinstance(e, Bool):
        return "true" if e.value else "false"
    if isinstance(e, CondList):
        return "{" + ", ".join(text_of(i) for i in e.items) + "}"
    if isinstance(e, Time):
        return "time"
    if isinstance(e, StringLit):
        return f'"{e.value}"'
    if isinstance(e, ArrayLit):
        return "[" + ", ".join(text_of(i) for i in e.items) + "]"
    if isinstance(e, Call):
        return f"{e.func}({', '.join(text_of(a) for a in e.args)})"
    if isinstance(e, Der):
        return f"der({text_of(e.arg)})"
    if isinstance(e, Reduction):
        return f"{e.op}({text_of(e.body)} for {e.index} in {text_of(e.lo)}:{text_of(e.hi)})"
    if isinstance(e, IfExpr):
        text = f"if {text_of(e.cond)} then {text_of(e.then)} else {text_of(e.else_)}"
        return f"({text})" if outer else text
    if isinstance(e, Unary):
        inner = 7 if e.op == "-" else 3
        text = ("-" if e.op == "-" else "not ") + text_of(e.operand, inner)
    else:
        inner = _TEXT_PRECEDENCE[e.op]
        right = inner + (0 if e.op == "^" else 1)
        text = f"{text_of(e.left, inner + (1 if e.op == '^' else 0))} {e.op} " \
               f"{text_of(e.right, right)}"
        if e.op == "^":
            text = text.replace(" ^ ", "^")
    return f"({text})" if inner < outer else text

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
    default: Expr | None  # an ArrayLit for an array given one value each
    unit: Unit | None
    doc: str
    span: Span
    size: Expr | None = None  # an array of parameters
    type: str = "Real"  # "Real", "Integer" or "Boolean"


@dataclass(frozen=True)
class Const:
    name: str
    value: Expr
    unit: Unit | None
    doc: str
    span: Span
    type: str | None = None  # "Boolean", "Integer" or "Real" where declared, else its value's


@dataclass(frozen=True)
class Var:
    name: str
    unit: Unit | None
    doc: str
    span: Span
    size: Expr | None = None  # an array of variables
    start: Expr | None = None  # `discrete n = start;` (None: false or 0)
    discrete: bool = False  # changed only at events: by `when` bodies or a discrete equation
    type: str = "Real"  # "Real", "Integer" or "Boolean" (a `var` is Real)


@dataclass(frozen=True)
class Pole:
    name: str
    members: tuple[Path, ...]
    doc: str
    span: Span
    flows: tuple[bool, ...] = ()  # per member: a `flow` (through) quantity; empty: none
    side: str = ""  # `at left`: where a diagram draws it (left, right, top, bottom); "" unsaid

    def is_flow(self, k: int) -> bool:
        return bool(self.flows) and self.flows[k]

    @property
    def has_flow(self) -> bool:
        return any(self.flows)


POLE_SIDES = ("left", "right", "top", "bottom")


def pole_side(words, span_of) -> tuple[str, list[Diagnostic]]:
    """The side of a pole's `at left` from the words after its members (none, or two names:
    `at` is no keyword), and the error where they say none of the four sides."""
    if not words:
        return "", []
    at, side = map(str, words)
    if at == "at" and side in POLE_SIDES:
        return side, []
    return "", [Diagnostic("error", "after a pole's members comes its side in a diagram, "
                           "`at left`, `at right`, `at top` or `at bottom`", span_of(*words))]


@dataclass(frozen=True)
class Modifier:
    target: Path
    value: Expr
    span: Span


@dataclass(frozen=True)
class Instance:
    type_name: str  # as written: short (`Resistor`) or qualified (`electrical.Resistor`)
    type_span: Span
    name: str
    modifiers: tuple[Modifier, ...]
    doc: str
    span: Span
    size: Expr | None = None  # an array of instances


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
class Action:
    """In a `when` body: `n := expr;` (assign), `reinit(x, expr);`, `terminate("...");`."""

    kind: str
    target: Path | None
    value: Expr  # for terminate: the message as a StringLit
    span: Span


@dataclass(frozen=True)
class When:
    """`when cond { ... }`: the body runs at the instant cond turns from false to true."""

    cond: Expr  # a CondList for `when {c1, c2}`
    body: tuple[Action, ...]
    span: Span
    elsewhen: tuple["When", ...] = ()  # the branches after the first, in order


@dataclass(frozen=True)
class Initial:
    """`initial { ... }`: equations that hold at the start only."""

    body: tuple["Statement", ...]
    span: Span


@dataclass(frozen=True)
class StateHint:
    """`state x, y;`: prefer these variables as states where index reduction has a choice."""

    names: tuple[Path, ...]
    span: Span


@dataclass(frozen=True)
class Connect:
    """`connect(a, b, ...)`: poles joined into one connection set."""

    poles: tuple[Path, ...]
    span: Span


@dataclass(frozen=True)
class For:
    """`for index in lo:hi { body }`, unrolled when flattening."""

    index: str
    lo: Expr
    hi: Expr
    body: tuple["Statement", ...]
    span: Span
    index_span: Span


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
    | Tear | StateHint | Connect | For | Initial | When | Simulate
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
    """`import "parts.spec";` (`path`, relative to the importing file) or `import fluid.pipes;`
    (`package`, found on the library path; then `path` is empty)."""

    path: str
    span: Span
    package: str = ""


@dataclass(frozen=True)
class SpecFile:
    path: str
    imports: tuple[Import, ...]
    functions: tuple[FnDecl, ...]
    components: tuple[Component, ...]
    package: str = ""  # `package P;`: the package of its components and functions; "" the root

    def qualified(self, name: str) -> str:
        return f"{self.package}.{name}" if self.package else name
