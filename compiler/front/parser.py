"""Parse .spec text into the AST (`syntax`).

lark's LALR parser runs with the `_ToAst` transformer inline, so the tree is built bottom-up as the
parser reduces, with no recursion: an expression nested thousands deep cannot overflow the Python
stack here, and the depth limit below keeps it from overflowing any later pass.
"""

from __future__ import annotations

import math
from pathlib import Path as FsPath

from lark import Token, Transformer
from lark.exceptions import UnexpectedInput

from . import syntax as ast
from .builtins import REDUCTIONS
from ..diagnostics import SOURCES, Diagnostic, SpecError, Span, error
from .parser_tables import lalr_parser
from .syntax_errors import refuse_control_characters, syntax_error

MAX_EXPRESSION_DEPTH = 400


class _Size:
    """The `[n]` of a declaration, until the declaration takes it."""

    def __init__(self, expr):
        self.expr = expr


class _ToAst(Transformer):
    """Builds AST nodes as the parser reduces. `file` and `docs` are set before each parse."""

    def __init__(self):
        super().__init__()
        self.file = ""
        self.docs: dict[int, str] = {}
        self.depth: dict[int, int] = {}
        self.errors: list[Diagnostic] = []

    # ---- helpers --------------------------------------------------------------------------

    def span(self, first, last=None) -> Span:
        last = first if last is None else last
        a, b = _position(first), _position(last, end=True)
        return Span(self.file, a[0], a[1], b[0], b[1])

    def doc(self, line: int, string: Token | None = None) -> str:
        above = self.docs.get(line, "")
        after = string[1:-1] if string is not None else ""
        return f"{above}\n{after}" if above and after else above or after

    def expression(self, node, *children):
        depth = 1 + max((self.depth.get(id(c), 0) for c in children), default=0)
        if depth > MAX_EXPRESSION_DEPTH:
            raise SpecError(
                Diagnostic(
                    "error",
                    f"expression is nested too deeply (more than {MAX_EXPRESSION_DEPTH} levels); "
                    "split it with intermediate variables",
                    node.span,
                )
            )
        self.depth[id(node)] = depth
        return node

    # ---- file and component ---------------------------------------------------------------

    def start(self, items):
        imports = tuple(i for i in items if isinstance(i, ast.Import))
        functions = tuple(i for i in items if isinstance(i, ast.FnDecl))
        components = tuple(i for i in items if isinstance(i, ast.Component))
        packages = [(k, i) for k, i in enumerate(items) if isinstance(i, tuple)]
        package = ""
        for k, (name, span) in packages:
            if k != 0 or package:
                self.errors.append(Diagnostic(
                    "error", "`package` is the file's first statement, and there is only one",
                    span))
            else:
                package = name
        return ast.SpecFile(self.file, imports, functions, components, package)

    def package_stmt(self, c):
        path = c[1]
        if path.is_indexed:
            self.errors.append(Diagnostic("error", "a package name has no index", path.span))
        return path.dotted, self.span(c[0])

    def import_stmt(self, c):
        if isinstance(c[1], ast.Path):  # a package, by its dotted name
            if c[1].is_indexed:
                self.errors.append(Diagnostic("error", "a package name has no index", c[1].span))
            return ast.Import("", self.span(c[0], c[1]), c[1].dotted)
        return ast.Import(c[1][1:-1], self.span(c[0], c[1]))

    def component(self, c):
        keyword, name = c[0], c[1]
        extends = extends_span = None
        body = c[2:]
        if body and isinstance(body[0], Token) and body[0].type == "EXTENDS":
            extends, extends_span = self._type_name(body[1]), body[1].span
            body = body[2:]
        statements = []
        for item in body:
            statements.extend(item if isinstance(item, list) else [item])
        return ast.Component(
            str(name), extends, extends_span, tuple(statements), self.doc(keyword.line),
            self.span(name),
        )

    # ---- declarations ---------------------------------------------------------------------

    def _decl_parts(self, rest):
        default = unit = string = size = None
        for item in rest:
            if isinstance(item, ast.Unit):
                unit = item
            elif isinstance(item, _Size):
                size = item.expr
            elif isinstance(item, Token) and item.type == "STRING":
                string = item
            else:
                default = item
        return default, unit, string, size

    def size(self, c):
        return _Size(c[0])

    def param_decl(self, c):
        kind = "Real"
        if _is_type(c[1]):
            kind, c = str(c[1]), [c[0]] + list(c[2:])
        default, unit, string, size = self._decl_parts(c[2:])
        return ast.Param(str(c[1]), default, unit, self.doc(c[0].line, string), self.span(c[1]),
                         size, kind)

    def const_decl(self, c):
        kind = None
        if _is_type(c[1]):
            kind, c = str(c[1]), [c[0]] + list(c[2:])
        value, unit, string, _ = self._decl_parts(c[2:])
        return ast.Const(str(c[1]), value, unit, self.doc(c[0].line, string), self.span(c[1]),
                         kind)

    def var_decl(self, c):
        line = c[0].line
        return [
            ast.Var(name, unit, self.doc(line) if not string else string, span, size)
            for name, unit, string, span, size in c[1:]
        ]

    def discrete_decl(self, c):
        line = c[0].line
        kind, items = (str(c[1]), c[2:]) if _is_type(c[1]) else ("Real", c[1:])
        return [ast.Var(name, unit, self.doc(line) if not string else string, span, None, start,
                        True, kind)
                for name, start, unit, string, span in items]

    def discrete_item(self, c):
        start, unit, string, _ = self._decl_parts(c[1:])
        return (str(c[0]), start, unit, string[1:-1] if string else "", self.span(c[0]))

    def when_stmt(self, c):
        branches = tuple(a for a in c[2:] if isinstance(a, ast.When))
        body = tuple(a for a in c[2:] if isinstance(a, ast.Action))
        return ast.When(c[1], body, self.span(c[0]), branches)

    def elsewhen(self, c):
        return ast.When(c[1], tuple(c[2:]), self.span(c[0]))

    def cond_list(self, c):
        items = tuple(c)
        return ast.CondList(items, _join(items[0].span, items[-1].span))

    def name_atom(self, c):
        path = c[0]
        if path.dotted in ("true", "false"):
            return ast.Bool(path.dotted == "true", path.span)
        return path

    def initial_call(self, c):
        return ast.Call("initial", (), self.span(c[0]))

    def assign_action(self, c):
        return ast.Action("assign", c[0], c[2], _join(c[0].span, c[2].span))

    def reinit_action(self, c):
        return ast.Action("reinit", c[1], c[2], self.span(c[0], c[0]))

    def terminate_action(self, c):
        return ast.Action("terminate", None, ast.StringLit(c[1][1:-1], self.span(c[1])),
                          self.span(c[0]))

    def no_event(self, c):
        return self.expression(ast.Call("noEvent", (c[1],), _join(self.span(c[0]), c[1].span)),
                               c[1])

    def sample(self, c):
        return self.expression(ast.Call("sample", (c[1], c[2]), _join(self.span(c[0]),
                                                                       c[2].span)), c[1], c[2])

    def var_item(self, c):
        _, unit, string, size = self._decl_parts(c[1:])
        return (str(c[0]), unit, string[1:-1] if string else "", self.span(c[0]), size)

    def pole_decl(self, c):
        members = [m for m in c[2:] if isinstance(m, tuple)]
        side, problems = ast.pole_side(c[2 + len(members):], self.span)
        self.errors.extend(problems)
        flows = tuple(flow for flow, _ in members)
        return ast.Pole(str(c[1]), tuple(path for _, path in members), self.doc(c[0].line),
                        self.span(c[1]), flows if any(flows) else (), side)

    def pole_member(self, c):
        return (len(c) == 2, c[-1])

    def _type_name(self, path: ast.Path) -> str:
        if path.is_indexed:
            self.errors.append(Diagnostic("error", "a component type has no index", path.span))
        return ".".join(path.parts)

    def instance_decl(self, c):
        type_path, name = c[0], c[1]
        size = next((i.expr for i in c[2:] if isinstance(i, _Size)), None)
        modifiers = next((tuple(i) for i in c[2:] if isinstance(i, list)), ())
        return ast.Instance(
            self._type_name(type_path),
            type_path.span,
            str(name),
            modifiers,
            self.doc(type_path.span.line),
            self.span(name),
            size,
        )

    def instance_args(self, c):
        return list(c)

    def modifier(self, c):
        return ast.Modifier(c[0], c[1], c[0].span)

    def array(self, c):
        items = tuple(c)
        return ast.ArrayLit(items, _join(items[0].span, items[-1].span))

    def fn_decl(self, c):
        name, params, body = c[1], c[2:-1], c[-1]
        return ast.FnDecl(
            str(name), tuple(str(p) for p in params), body, self.doc(c[0].line), self.span(name)
        )

    # ---- units ----------------------------------------------------------------------------

    def unit(self, c):
        expr = c[0]
        text = _unit_text(expr)
        return ast.Unit(expr, text, expr.span)

    def unit_product(self, c):
        node = c[0]
        for op, right in zip(c[1::2], c[2::2]):
            node = ast.UnitBinary(str(op), node, right, _join(node.span, right.span))
        return node

    def unit_power(self, c):
        base, (exponent, exp_span) = c
        return ast.UnitPower(base, exponent, _join(base.span, exp_span))

    def unit_exponent(self, c):
        text = "".join(str(t) for t in c)
        span = self.span(c[0], c[-1])
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not value.is_integer() or abs(value) > 1000:
            self.errors.append(
                Diagnostic("error", f"a unit exponent must be an integer, not `{text}`", span)
            )
            value = 1
        return int(value), span

    def unit_name(self, c):
        return ast.UnitName(str(c[0]), self.span(c[0]))

    def unit_number(self, c):
        return ast.UnitNumber(str(c[0]), self.span(c[0]))

    # ---- behaviour ------------------------------------------------------------------------

    def equation(self, c):
        return ast.Equation(c[0], c[1], _join(c[0].span, c[1].span))

    def init_stmt(self, c):
        return ast.Init(c[1], c[2], self.span(c[0], c[2].span and c[1]))

    def connect_stmt(self, c):
        poles = tuple(c[1:])
        span = _join(self.span(c[0]), poles[-1].span)
        if len(poles) < 2:
            self.errors.append(Diagnostic(
                "error", "`connect` joins two or more poles: `connect(a, b, ...)`", span))
        return ast.Connect(poles, span)

    def for_stmt(self, c):
        keyword, index, _in, (lo, hi) = c[:4]
        body = []
        for item in c[4:]:
            body.extend(item if isinstance(item, list) else [item])
        return ast.For(str(index), lo, hi, tuple(body), self.span(keyword, index),
                       self.span(index))

    def initial_block(self, c):
        body = []
        for item in c[1:]:
            body.extend(item if isinstance(item, list) else [item])
        return ast.Initial(tuple(body), self.span(c[0]))

    def range(self, c):
        return c[0], c[1]

    def relation(self, c):
        items = list(c)
        inputs_part = items.pop(0) if not (isinstance(items[0], Token)) else []
        arrow, outputs, function = items[0], items[1], items[2]
        scalar_token = items[3] if len(items) > 3 else None
        subtasks = [i for i in inputs_part if isinstance(i, ast.Subtask)]
        inputs = [i for i in inputs_part if isinstance(i, ast.Path)]
        first = inputs_part[0].span if inputs_part else self.span(arrow)
        span = _join(first, outputs[-1].span)
        seen_input = False
        for item in inputs_part:
            if isinstance(item, ast.Path):
                seen_input = True
            elif seen_input:
                self.errors.append(
                    Diagnostic(
                        "error",
                        "subtasks `[x -> y]` must come before the inputs of a relation",
                        item.span,
                    )
                )
        if scalar_token is not None and str(scalar_token) != "scalar":
            self.errors.append(
                Diagnostic(
                    "error",
                    f"unknown marker `{scalar_token}` after the host function; "
                    "the only marker is `scalar`",
                    self.span(scalar_token),
                )
            )
        return ast.Relation(
            tuple(subtasks),
            tuple(inputs),
            tuple(outputs),
            function,
            scalar_token is not None,
            self.doc(first.line),
            span,
        )

    def relation_inputs(self, c):
        return list(c)

    def subtask(self, c):
        if isinstance(c[0], Token):
            inputs, arrow, outputs = [], c[0], c[1]
        else:
            inputs, arrow, outputs = c[0], c[1], c[2]
        first = inputs[0].span if inputs else self.span(arrow)
        return ast.Subtask(tuple(inputs), tuple(outputs), _join(first, outputs[-1].span))

    def path_list(self, c):
        return list(c)

    def assert_stmt(self, c):
        message = c[2][1:-1] if len(c) > 2 else ""
        return ast.Assert(c[1], message, self.span(c[0], c[-1] if len(c) > 2 else c[0]))

    def goal_stmt(self, c):
        if isinstance(c[1], Token):
            inputs, outputs = [], c[2]
        else:
            inputs, outputs = c[1], c[3]
        return ast.Goal(tuple(inputs), tuple(outputs), self.span(c[0]))

    def tear_stmt(self, c):
        return ast.Tear(tuple(c[1]), self.span(c[0]))

    def state_stmt(self, c):
        return ast.StateHint(tuple(c[1]), self.span(c[0]))

    # ---- simulate -------------------------------------------------------------------------

    def simulate_block(self, c):
        settings = tuple(i for i in c[1:] if isinstance(i, ast.Setting))
        sweeps = tuple(i for i in c[1:] if isinstance(i, ast.Sweep))
        return ast.Simulate(settings, sweeps, self.span(c[0]))

    def setting(self, c):
        return ast.Setting(str(c[0]), c[1], self.span(c[0]))

    def value_tuple(self, c):
        return tuple(c)

    def sweep(self, c):
        kind, args = c[2]
        return ast.Sweep(c[1], kind, tuple(args), c[1].span)

    def sweep_list(self, c):
        return "list", list(c)

    def sweep_call(self, c):
        return str(c[0]), list(c[1:])

    # ---- expressions ----------------------------------------------------------------------

    def if_expr(self, c):
        node = ast.IfExpr(c[1], c[3], c[5], self.span(c[0], c[5].span and c[4]))
        return self.expression(node, c[1], c[3], c[5])

    def _binary_chain(self, c):
        node = c[0]
        for op, right in zip(c[1::2], c[2::2]):
            node = self.expression(
                ast.Binary(str(op), node, right, _join(node.span, right.span)), node, right
            )
        return node

    or_expr = and_expr = sum = product = comparison = _binary_chain

    def not_op(self, c):
        return self.expression(ast.Unary("not", c[1], _join(self.span(c[0]), c[1].span)), c[1])

    def negate(self, c):
        return self.expression(ast.Unary("-", c[1], _join(self.span(c[0]), c[1].span)), c[1])

    def power(self, c):
        base, exponent = c
        node = ast.Binary("^", base, exponent, _join(base.span, exponent.span))
        return self.expression(node, base, exponent)

    def number(self, c):
        token = c[0]
        value = float(token)
        if math.isinf(value):
            self.errors.append(
                Diagnostic(
                    "error",
                    f"number `{token}` is too large for a 64-bit float (the largest is about 1.8e308)",
                    self.span(token),
                )
            )
            value = 0.0
        return ast.Number(value, str(token), self.span(token))

    def path(self, c):
        parts = tuple(str(name) for name, _, _ in c)
        indices = tuple(index for _, index, _ in c)
        last_end = c[-1][2]
        span = Span(self.file, c[0][0].line, c[0][0].column, *last_end)
        return ast.Path(parts, span, indices if any(i is not None for i in indices) else ())

    def path_part(self, c):
        name = c[0]
        if len(c) == 1:
            return name, None, (name.end_line, name.end_column)
        index = c[1]
        # the span runs to the `]` after the index, which the grammar does not keep
        return name, index, (index.span.end_line, index.span.end_column + 1)

    def string(self, c):
        return ast.StringLit(c[0][1:-1], self.span(c[0]))

    def reduction(self, c):
        path, body, _for, index, _in, (lo, hi) = c
        op = path.dotted
        span = _join(path.span, hi.span)
        if op not in REDUCTIONS:
            self.errors.append(Diagnostic(
                "error", f"`{op}(... for {index} in ...)` is not a reduction; the reductions are "
                + ", ".join(f"`{r}`" for r in REDUCTIONS), path.span))
        node = ast.Reduction(op, body, str(index), lo, hi, span)
        return self.expression(node, body, lo, hi)

    def time(self, c):
        return ast.Time(self.span(c[0]))

    def call(self, c):
        name, args = c[0], c[1:]
        if name.is_indexed:
            self.errors.append(Diagnostic("error", "a function name has no index", name.span))
        end = args[-1].span if args else name.span
        node = ast.Call(".".join(name.parts), tuple(args), _join(name.span, end))
        return self.expression(node, *args)

    def der(self, c):
        return self.expression(ast.Der(c[1], _join(self.span(c[0]), c[1].span)), c[1])


def _position(item, end=False) -> tuple[int, int]:
    if isinstance(item, Token):
        return (item.end_line, item.end_column) if end else (item.line, item.column)
    span = item.span
    return (span.end_line, span.end_column) if end else (span.line, span.column)


def _is_type(item) -> bool:
    """The `Boolean` or `Integer` of a declaration."""
    return isinstance(item, Token) and item.type in ("BOOLEAN", "INTEGER")


def _join(first: Span, last: Span) -> Span:
    return Span(first.file, first.line, first.column, last.end_line, last.end_column)


def _unit_text(expr) -> str:
    if isinstance(expr, ast.UnitName):
        return expr.name
    if isinstance(expr, ast.UnitNumber):
        return expr.text
    if isinstance(expr, ast.UnitPower):
        return f"{_unit_text(expr.base)}^{expr.exponent}"
    right = _unit_text(expr.right)
    if isinstance(expr.right, ast.UnitBinary):
        right = f"({right})"
    return f"{_unit_text(expr.left)}{expr.op}{right}"


def _collect_docs(text: str) -> dict[int, str]:
    """Map the line of each declaration to the `///` lines right above it."""
    docs: dict[int, str] = {}
    pending: list[str] = []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if stripped.startswith("///"):
            pending.append(stripped[3:].strip())
        elif stripped:
            if pending:
                docs[number] = "\n".join(pending)
            pending = []
        else:
            pending = []
    return docs


_GRAMMAR = (FsPath(__file__).parent / "grammar.lark").read_text()
_transformer = _ToAst()


_lark = lalr_parser(_GRAMMAR, _transformer)


def parse(text: str, file: str) -> ast.SpecFile:
    """Parse the text of one file. Raises SpecError with the place of the first syntax error."""
    refuse_control_characters(text, file)
    _transformer.file = file
    _transformer.docs = _collect_docs(text)
    _transformer.depth = {}
    _transformer.errors = []
    try:
        tree = _lark.parse(text)
    except UnexpectedInput as exc:
        raise SpecError(syntax_error(_lark, exc, text, file)) from None
    finally:
        _transformer.depth = {}
    if _transformer.errors:
        raise SpecError(_transformer.errors)
    return tree


def tokens(text: str):
    """The tokens of `text` as the parser reads them, comments left out, one at a time, up to
    the first character that begins no token."""
    try:
        yield from _lark.lex(text)
    except UnexpectedInput:
        return


def read_and_parse(path: str) -> tuple[str, ast.SpecFile]:
    """Read a file as UTF-8 and parse it; an unreadable file is a SpecError without a place."""
    try:
        raw = FsPath(path).read_bytes()
    except OSError as exc:
        raise error(f"cannot read `{path}`: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8").removeprefix("\ufeff")  # a byte-order mark, as editors write
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        column = exc.start - (before.rfind(b"\n") + 1) + 1
        SOURCES.add(path, raw.decode("utf-8", errors="replace"))
        raise error(
            "this file is not valid UTF-8 text", Span(path, line, column, line, column + 1)
        ) from None
    SOURCES.add(path, text)
    return text, parse(text, path)
