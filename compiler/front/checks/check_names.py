"""The checks of names: what a component type's declarations hold, and where each name stands.

`ExpressionChecker` checks an expression wherever it stands: every name in it (its kind, its
indices), `time` and `der`, reductions, and each call (of a built-in, a table or a declared
function). `DeclarationChecker` checks the declarations: array sizes, defaults and start values,
the members of poles, the bodies of functions, the values given to an instance. Both work on one
`CheckContext`, the component type under check, which the statement checks share.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .. import builtins
from .. import syntax as ast
from ...diagnostics import Reporter, did_you_mean, source_text
from ..program import ComponentType, Program, Resolved, UnknownName, kind_word, lookup
from ..units import looks_like_unit

# What an expression may name, by where it stands.
DYNAMIC = frozenset({"param", "const", "var"})
STATIC = frozenset({"param", "const"})
CONST = frozenset({"const"})
VAR = frozenset({"var"})

# Where initial() may stand: what the event iteration evaluates.
_AT_EVENTS = ("a `when` condition", "a `when` body", "a discrete equation")

# Where a whole array (a name without an index) may stand instead of a number.
_WHOLE_ARRAY_WHERE = ("a parameter's default", "a parameter value", "an argument of `interp`",
                      "`record`", "`init`", "`tear`", "`state`", "an `init` value")


@dataclass
class CheckContext:
    """The component type under check, and the `for` indices in scope where the checks stand."""

    program: Program
    ctype: ComponentType
    ambiguous_functions: dict[str, list[str]]  # a short name -> the qualified ones it may mean
    reporter: Reporter
    indices: frozenset[str] = frozenset()
    own: set[int] = field(init=False)  # id() of the statements written in this type's body

    def __post_init__(self) -> None:
        self.own = set(map(id, self.ctype.decl.body))

    def owned(self, stmt) -> bool:
        """Inherited statements were checked in their own component; check each place once."""
        return id(stmt) in self.own

    def kind(self, path: ast.Path) -> str | None:
        """The kind of what `path` names ("param", ...), or None where it names nothing."""
        try:
            return lookup(self.program, self.ctype, path).kind
        except UnknownName:
            return None


class ExpressionChecker:
    """Names, kinds, indices and calls in an expression; `allowed` is the set of member kinds an
    expression may name where it stands, `where` says that place in a message."""

    def __init__(self, ctx: CheckContext):
        self.ctx = ctx
        self.program, self.ctype, self.reporter = ctx.program, ctx.ctype, ctx.reporter

    def name(self, path: ast.Path, allowed, where: str, locals_=frozenset()) -> Resolved | None:
        """What `path` names, if that is of a kind `allowed` here and indexed as declared; else
        None, with an error (none for a built-in constant where constants may stand)."""
        try:
            found = lookup(self.program, self.ctype, path)
        except UnknownName as exc:
            if len(path.parts) == 1 and path.parts[0] in builtins.CONSTANTS and "const" in allowed:
                return None
            if path.dotted in ("true", "false"):
                self.reporter.error(f"`{path.dotted}` is the value of a yes/no setting "
                                    "(`events = true;`), not a number", path.span)
                return None
            self.reporter.error(exc.message, exc.span)
            return None
        if not self.indexing(path, where in _WHOLE_ARRAY_WHERE, locals_):
            return None
        if found.kind not in allowed:
            self.reporter.error(
                f"`{path.dotted}` is a {kind_word(found.kind)}; {where} "
                f"{_allowed_words(allowed)}",
                path.span,
            )
            return None
        return found

    def indexing(self, path: ast.Path, whole: bool, locals_) -> bool:
        """Every array part of a path has an index (the last may go without where a whole array
        may stand), no other part has one, and the indices are constant expressions."""
        owner, ok = self.ctype, True
        for k, part in enumerate(path.parts):
            found = owner.member(part) if owner is not None else None
            if found is None:
                return ok
            kind, decl = found
            index = path.index(k)
            size = getattr(decl, "size", None)
            shown = ".".join(path.parts[: k + 1])
            if index is not None:
                if size is None:
                    self.reporter.error(f"`{shown}` is not an array; it takes no index",
                                        index.span)
                    ok = False
                else:
                    self.expr(index, CONST, "an index", allow_time=False, locals_=locals_)
            elif size is not None and not (whole and k == len(path.parts) - 1):
                n = ast.text_of(size)
                self.reporter.error(
                    f"`{shown}` is an array of {n}; give an index (`{shown}[1]`)"
                    + (f" or use a reduction (`sum({shown}[i] for i in 1:{n})`)"
                       if kind in ("param", "var") else ""),
                    path.span)
                ok = False
            owner = self.program.type_of(decl) if kind == "instance" else None
        return ok

    def value(self, e, allowed, where: str) -> None:
        """A value where an array may stand: an array literal, or an expression."""
        if isinstance(e, ast.ArrayLit):
            for item in e.items:
                if isinstance(item, ast.ArrayLit):
                    self.reporter.error("arrays have one dimension: an element of an array "
                                        "literal is a number", item.span)
                else:
                    self.expr(item, allowed, where)
        else:
            self.expr(e, allowed, where)

    def expr(self, e, allowed, where: str, allow_time: bool = True, locals_=frozenset()) -> None:
        """Every name and call in `e`; `locals_` are the names bound around it (the parameters
        of a function, the indices of reductions)."""
        stack = [(e, locals_ | self.ctx.indices)]
        while stack:
            node, names = stack.pop()
            if isinstance(node, ast.Path):
                if len(node.parts) == 1 and node.parts[0] in names:
                    continue
                if len(node.parts) == 1 and node.parts[0] in builtins.CONSTANTS \
                        and self.ctype.member(node.parts[0]) is None:
                    continue
                self.name(node, allowed, where, names)
                continue  # its indices were checked with it
            if isinstance(node, ast.ArrayLit):
                self.reporter.error(
                    "an array literal `[...]` stands only as the value of an array parameter "
                    "or as an argument of `interp`", node.span)
                continue
            if isinstance(node, ast.StringLit):
                self.reporter.error("a string stands only as an argument of `table`",
                                    node.span)
                continue
            if isinstance(node, ast.Reduction):
                stack.append((node.lo, names))
                stack.append((node.hi, names))
                if node.index in names or self.ctype.member(node.index) is not None:
                    self.reporter.error(f"the index `{node.index}` hides another name; choose "
                                        "another", node.span)
                stack.append((node.body, names | {node.index}))
                continue
            if isinstance(node, ast.Call) and node.func == "sample":
                self.reporter.error("`sample(t0, dt)` is true at its instants only: it stands "
                                    "only as the whole condition of a `when`", node.span)
                continue
            if isinstance(node, ast.Call) and node.func in builtins.TABLES \
                    and node.func not in self.ctype.functions:
                self._table_call(node, allowed, where, names)
                continue
            if isinstance(node, ast.Time):
                if not allow_time or "var" not in allowed:
                    self.reporter.error(f"`time` cannot be used in {where}", node.span)
            elif isinstance(node, ast.Der):
                if "var" not in allowed:
                    self.reporter.error(f"`der` cannot be used in {where}", node.span)
                elif not isinstance(node.arg, ast.Path):
                    self.reporter.error(
                        "`der` takes a variable, not an expression; introduce a variable for it",
                        node.arg.span,
                    )
                    stack.append((node.arg, names))
                else:
                    self.name(node.arg, VAR, "`der`", names)
            else:
                if isinstance(node, ast.Call) and node.func in builtins.EVENT_FUNCTIONS \
                        and node.func not in self.ctype.functions:
                    self._event_call(node, where)
                    if node.func != "initial":
                        continue
                if isinstance(node, ast.Call):
                    self._call(node)
                stack.extend((c, names) for c in ast.children(node))

    def _event_call(self, call: ast.Call, where: str) -> None:
        """pre(y), edge(b), change(v) of a discrete variable; initial() where the event
        iteration evaluates it: in `when` conditions and bodies and discrete equations."""
        if call.func == "initial":
            if where not in _AT_EVENTS:
                self.reporter.error(
                    "`initial()` stands in `when` conditions and bodies and in discrete "
                    f"equations, which the event iteration evaluates; not in {where}",
                    call.span)
            return
        if not self._call(call):
            return
        arg = call.args[0]
        if not isinstance(arg, ast.Path):
            self.reporter.error(f"`{call.func}` takes a discrete variable, not an expression",
                                arg.span)
            return
        found = self.name(arg, VAR, f"`{call.func}`")
        if found is not None and not found.decl.discrete:
            self.reporter.error(
                f"`{arg.dotted}` is a continuous variable; `{call.func}` takes a `discrete` "
                f"variable (its value just before an event: only discrete variables hold one)",
                arg.span)

    def _table_call(self, call: ast.Call, allowed, where: str, names) -> None:
        """interp(x, xs, ys): xs and ys array literals or array parameters; table(t, "file",
        "column"): two strings (the file is looked at when flattening)."""
        if not self._call(call):
            return
        first, *rest = call.args
        self.expr(first, allowed, where, locals_=names)
        if call.func == "table":
            for arg in rest:
                if not isinstance(arg, ast.StringLit):
                    self.reporter.error(
                        "`table(t, \"file.csv\", \"column\")` takes the file and the column as "
                        "strings", arg.span)
            return
        for arg in rest:
            if isinstance(arg, ast.ArrayLit):
                self.value(arg, STATIC, "an argument of `interp`")
            elif isinstance(arg, ast.Path):
                found = self.name(arg, STATIC, "an argument of `interp`")
                if found is not None and getattr(found.decl, "size", None) is None \
                        and not arg.is_indexed:
                    self.reporter.error(
                        f"`{arg.dotted}` is not an array; `interp` takes the points as array "
                        "literals (`[0, 1, 2]`) or array parameters", arg.span)
            else:
                self.reporter.error(
                    "`interp(x, xs, ys)` takes the points as array literals (`[0, 1, 2]`) or "
                    "array parameters", arg.span)

    def _call(self, call: ast.Call) -> bool:
        fn = self.ctype.functions.get(call.func)
        if call.func in self.ctx.ambiguous_functions and fn is None:
            self.reporter.error(
                f"`{call.func}` is declared in several imported packages; write one of "
                + ", ".join(f"`{q}`" for q in self.ctx.ambiguous_functions[call.func]),
                call.span)
            return False
        if fn is not None:
            least = most = len(fn.params)
        else:
            bounds = builtins.arity(call.func)
            if bounds is None:
                known = [*builtins.FUNCTIONS, *builtins.SOURCES, *self.ctype.functions]
                hint = did_you_mean(call.func, known)
                if call.func in builtins.SWEEP_KINDS:
                    hint = f"; `{call.func}(...)` is only for `sweep` in a `simulate` block"
                self.reporter.error(f"unknown function `{call.func}`{hint}", call.span)
                return False
            least, most = bounds
        n = len(call.args)
        if n < least or (most is not None and n > most):
            self.reporter.error(
                f"`{call.func}` takes {builtins.arity_text(least, most)}, but {n} "
                f"{'was' if n == 1 else 'were'} given",
                call.span,
            )
            return False
        return True


class DeclarationChecker:
    """The declarations of a component type: sizes, defaults, start values, pole members,
    function bodies and the values given per instance."""

    def __init__(self, ctx: CheckContext, expressions: ExpressionChecker):
        self.ctx, self.expressions = ctx, expressions
        self.program, self.ctype, self.reporter = ctx.program, ctx.ctype, ctx.reporter

    def check(self) -> None:
        c = self.ctype
        self._functions()
        for p in c.params.values():
            if self.ctx.owned(p):
                self._size(p)
                if p.default is not None:
                    self.expressions.value(p.default, STATIC, "a parameter's default")
        for k in c.consts.values():
            if self.ctx.owned(k):
                self.expressions.expr(k.value, CONST, "a constant", allow_time=False)
        for v in c.vars.values():
            if self.ctx.owned(v):
                self._size(v)
                if v.discrete and v.start is not None:
                    self.expressions.expr(v.start, STATIC,
                                          "the start value of a `discrete` variable",
                                          allow_time=False)
        for pole in c.poles.values():
            if self.ctx.owned(pole):
                for m in pole.members:
                    self.expressions.name(m, VAR, "a pole")
                    first = next(f for f in pole.members if f.dotted == m.dotted)
                    if first is not m:
                        self.reporter.error(
                            f"`{m.dotted}` is a member of pole `{pole.name}` twice; a pole "
                            "lists each variable once", m.span,
                            notes=[("first listed here", first.span)])
        for inst in c.instances.values():
            if self.ctx.owned(inst):
                self._size(inst)
                self._instance(inst)

    def _functions(self) -> None:
        own_fns = [s for s in self.ctype.decl.body if isinstance(s, ast.FnDecl)]
        file_fns = self.program.files.files[self.ctype.file].functions
        is_first_of_file = self.ctype.decl is self.program.files.files[self.ctype.file].components[0]
        for fn in own_fns + (list(file_fns) if is_first_of_file else []):
            if len(set(fn.params)) != len(fn.params):
                self.reporter.error(f"function `{fn.name}` names a parameter twice", fn.span)
            allowed = DYNAMIC if fn in own_fns else frozenset()
            self.expressions.expr(fn.body, allowed, f"the body of `{fn.name}`",
                                  locals_=frozenset(fn.params))
        for fn in own_fns + (list(file_fns) if is_first_of_file else []):
            cycle = _recursion(fn, self.ctype.functions)
            if cycle:
                self.reporter.error(
                    "functions are inlined, so they cannot call themselves: "
                    + " -> ".join(f"`{f}`" for f in cycle),
                    fn.span,
                )

    def _size(self, decl) -> None:
        """`[n]` of a declaration: a constant expression of `const`s and integer literals."""
        if decl.size is None:
            return
        names = [n for n in ast.walk(decl.size) if isinstance(n, ast.Path)]
        bad = [n for n in names if self.ctx.kind(n) != "const"]
        if not bad:
            self.expressions.expr(decl.size, CONST, "an array size", allow_time=False)
            return
        text = source_text(decl.size.span) or ast.text_of(decl.size)
        if all(self.ctx.kind(n) is None for n in bad) and _reads_as_unit(decl.size):
            self.reporter.error(
                f"`{decl.name}[{text}]`: a unit is written after a space: "
                f"`{decl.name} [{text}]` (a `[` right after a name is an array size)",
                decl.size.span)
        elif any(self.ctx.kind(n) == "param" for n in bad):
            first = next(n for n in bad if self.ctx.kind(n) == "param")
            self.reporter.error(
                f"array sizes must be const: `{first.dotted}` is a parameter, known only at the "
                "run; declare it with `const`", first.span)
        else:
            self.expressions.expr(decl.size, CONST, "an array size", allow_time=False)

    def _instance(self, inst: ast.Instance) -> None:
        inner = self.program.type_of(inst)
        if inner is None:
            return  # the type name was reported where it was resolved
        if inner is self.ctype:
            self.reporter.error(f"component `{self.ctype.name}` cannot contain itself",
                                inst.type_span)
            return
        seen = set()
        for mod in inst.modifiers:
            if mod.target.dotted in seen:
                self.reporter.error(f"`{mod.target.dotted}` is given twice", mod.target.span)
            seen.add(mod.target.dotted)
            allowed = STATIC
            try:
                found = lookup(self.program, inner, mod.target)
            except UnknownName as exc:
                self.reporter.error(
                    exc.message.replace("unknown name", f"component `{inner.name}` has no parameter"),
                    exc.span,
                )
            else:
                if found.kind == "const":
                    allowed = CONST  # sizes may differ per instance: known when compiling
                elif found.kind != "param":
                    self.reporter.error(
                        f"`{mod.target.dotted}` is a {kind_word(found.kind)} of "
                        f"`{found.owner.name}`; only parameters and constants can be given per "
                        "instance (connect variables with an equation)",
                        mod.target.span,
                    )
            self.expressions.value(mod.value, allowed, "a parameter value")


def _reads_as_unit(e) -> bool:
    """An expression that reads as a unit: names of units, numbers, `*`, `/`, `^`."""
    names = []
    for node in ast.walk(e):
        if isinstance(node, ast.Path):
            if len(node.parts) > 1 or node.is_indexed:
                return False
            names.append(node.parts[0])
        elif isinstance(node, ast.Binary) and node.op not in ("*", "/", "^"):
            return False
        elif not isinstance(node, (ast.Path, ast.Number, ast.Binary, ast.Unary)):
            return False
    return any(looks_like_unit(n) for n in names)


def _allowed_words(allowed) -> str:
    if allowed == STATIC:
        return "can only use parameters and constants"
    if allowed == CONST:
        return "can only use constants"
    if allowed == VAR:
        return "needs a variable"
    if allowed == frozenset({"param", "var"}):
        return "needs a variable or a parameter"
    return "needs a variable, a parameter or a constant"


def _recursion(fn: ast.FnDecl, functions: dict[str, ast.FnDecl]) -> list[str]:
    """A call chain from fn back to itself, or []."""
    def calls(f: ast.FnDecl) -> list[str]:
        return [n.func for n in ast.walk(f.body)
                if isinstance(n, ast.Call) and n.func in functions]

    path, seen = [fn.name], set()
    def dfs(name: str) -> list[str] | None:
        for callee in calls(functions[name]):
            if callee == fn.name:
                return path + [callee]
            if callee not in seen:
                seen.add(callee)
                path.append(callee)
                found = dfs(callee)
                if found:
                    return found
                path.pop()
        return None
    if functions.get(fn.name) is not fn:
        return []
    return dfs(fn.name) or []
