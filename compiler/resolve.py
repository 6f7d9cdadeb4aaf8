"""Name resolution and the checks that need no planning.

`resolve` turns the parsed files into a `Program`: one `ComponentType` per component, with the
declarations of its `extends` chain merged in, every name in it checked, units turned into
dimensions. Later passes look names up through `lookup`, so there is one place that says what a
dotted path means.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import builtins
from . import syntax as ast
from .diagnostics import Reporter, Span, did_you_mean, error
from .loader import LoadedFiles
from .units import Dim, DimensionChecker, dimension_of

MEMBER_KINDS = ("param", "const", "var", "pole", "instance")


@dataclass
class ComponentType:
    name: str
    decl: ast.Component
    file: str
    params: dict[str, ast.Param] = field(default_factory=dict)
    consts: dict[str, ast.Const] = field(default_factory=dict)
    vars: dict[str, ast.Var] = field(default_factory=dict)
    poles: dict[str, ast.Pole] = field(default_factory=dict)
    instances: dict[str, ast.Instance] = field(default_factory=dict)
    functions: dict[str, ast.FnDecl] = field(default_factory=dict)
    equations: list[ast.Equation] = field(default_factory=list)
    inits: list[ast.Init] = field(default_factory=list)
    relations: list[ast.Relation] = field(default_factory=list)
    asserts: list[ast.Assert] = field(default_factory=list)
    goals: list[ast.Goal] = field(default_factory=list)
    tears: list[ast.Tear] = field(default_factory=list)
    simulate: ast.Simulate | None = None

    def member(self, name: str):
        """(kind, declaration) of a member name, or None."""
        for kind, table in (
            ("param", self.params),
            ("const", self.consts),
            ("var", self.vars),
            ("pole", self.poles),
            ("instance", self.instances),
        ):
            if name in table:
                return kind, table[name]
        return None

    def member_names(self) -> list[str]:
        return [*self.params, *self.consts, *self.vars, *self.poles, *self.instances]


@dataclass
class Program:
    files: LoadedFiles
    types: dict[str, ComponentType]
    dims: dict[int, Dim | None]  # id(declaration) -> dimension of its unit

    def component(self, name: str | None) -> ComponentType:
        """The component a command works on: by name, or the last one of the main file."""
        main = self.files.files[self.files.main]
        if name is None:
            if not main.components:
                raise error(f"`{self.files.main}` declares no component")
            return self.types[main.components[-1].name]
        if name not in self.types:
            raise error(
                f"no component named `{name}` in `{self.files.main}` or its imports"
                + did_you_mean(name, self.types)
            )
        return self.types[name]

    def dim(self, decl) -> Dim | None:
        return self.dims.get(id(decl))


@dataclass(frozen=True)
class Resolved:
    kind: str  # "param", "const", "var", "pole", "instance"
    decl: object
    owner: ComponentType  # the component type that declares it


class UnknownName(Exception):
    def __init__(self, message: str, span: Span):
        self.message, self.span = message, span


def lookup(program: Program, ctype: ComponentType, path: ast.Path) -> Resolved:
    """What a dotted path names, seen from inside `ctype`; UnknownName if nothing."""
    owner = ctype
    found = owner.member(path.parts[0])
    if found is None:
        raise UnknownName(
            f"unknown name `{path.parts[0]}`" + did_you_mean(path.parts[0], _visible(owner)),
            path.span,
        )
    for index, part in enumerate(path.parts[1:], start=1):
        kind, decl = found
        prefix = ".".join(path.parts[:index])
        if kind != "instance":
            raise UnknownName(f"`{prefix}` is a {_kind_word(kind)}; it has no member `{part}`", path.span)
        inner = program.types.get(decl.type_name)
        if inner is None:
            raise UnknownName(f"`{prefix}` has an unknown type", path.span)
        owner = inner
        found = owner.member(part)
        if found is None:
            raise UnknownName(
                f"component `{owner.name}` (the type of `{prefix}`) has no member `{part}`"
                + did_you_mean(part, owner.member_names()),
                path.span,
            )
    return Resolved(found[0], found[1], owner)


def _visible(ctype: ComponentType) -> list[str]:
    return ctype.member_names() + list(builtins.CONSTANTS)


def _kind_word(kind: str) -> str:
    return {
        "param": "parameter",
        "const": "constant",
        "var": "variable",
        "pole": "pole",
        "instance": "component instance",
    }[kind]


# ---- building the component types ------------------------------------------------------------


def resolve(files: LoadedFiles, reporter: Reporter) -> Program:
    declared: dict[str, tuple[ast.Component, str]] = {}
    for path, spec in files.files.items():
        for comp in spec.components:
            if comp.name in declared:
                first = declared[comp.name][0]
                reporter.error(
                    f"component `{comp.name}` is declared twice",
                    comp.span,
                    notes=[("first declared here", first.span)],
                )
                continue
            declared[comp.name] = (comp, path)

    file_functions = {path: _file_functions(spec, reporter) for path, spec in files.files.items()}
    visible_types: dict[str, set[str]] = {}
    visible_functions: dict[str, dict[str, ast.FnDecl]] = {}
    for path in files.files:
        order = files.visible_files(path)
        visible_types[path] = {c.name for p in order for c in files.files[p].components}
        functions: dict[str, ast.FnDecl] = {}
        for p in reversed(order):  # nearest last, so that a file's own functions win
            functions.update(file_functions[p])
        visible_functions[path] = functions

    program = Program(files, {}, {})

    def build(name: str) -> ComponentType | None:
        if name in program.types:
            return program.types[name]
        comp, path = declared[name]
        ctype = ComponentType(name, comp, path)
        ctype.functions.update(visible_functions[path])
        building.append(name)
        if comp.extends is not None:
            if comp.extends in building:
                cycle = building[building.index(comp.extends):] + [comp.extends]
                reporter.error("`extends` cycle: " + " -> ".join(f"`{c}`" for c in cycle),
                               comp.extends_span)
            elif comp.extends not in declared:
                reporter.error(
                    f"unknown component type `{comp.extends}` after `extends`"
                    + did_you_mean(comp.extends, declared),
                    comp.extends_span,
                )
            elif _check_visible(comp.extends, comp.extends_span, path, declared, visible_types,
                                reporter):
                base = build(comp.extends)
                if base is not None:
                    _inherit(ctype, base)
        building.pop()
        _add_own(ctype, comp, reporter)
        program.types[name] = ctype
        return ctype

    building: list[str] = []
    for name in declared:
        build(name)

    for ctype in program.types.values():
        for table in (ctype.params, ctype.consts, ctype.vars):
            for decl in table.values():
                if id(decl) not in program.dims:
                    program.dims[id(decl)] = dimension_of(decl.unit, reporter) if decl.unit else None
        _Checker(program, ctype, visible_types[ctype.file], declared, reporter).run()
    _check_containment(program, reporter)
    return program


def _check_containment(program: Program, reporter: Reporter) -> None:
    """A component may not contain itself through its instances: flattening would not end."""
    state: dict[str, int] = {}  # 1 while on the path, 2 when done

    def visit(name: str, path: list[tuple[str, ast.Instance]]) -> None:
        state[name] = 1
        for inst in program.types[name].instances.values():
            if inst.type_name not in program.types or inst.type_name == name:
                continue
            if state.get(inst.type_name) == 1:
                names = [n for n, _ in path] + [name, inst.type_name]
                start = names.index(inst.type_name)
                reporter.error(
                    "components contain each other: "
                    + " -> ".join(f"`{n}`" for n in names[start:]),
                    inst.type_span,
                )
            elif inst.type_name not in state:
                visit(inst.type_name, path + [(name, inst)])
        state[name] = 2

    for name in program.types:
        if name not in state:
            visit(name, [])


def _check_visible(type_name, span, path, declared, visible_types, reporter) -> bool:
    if type_name in visible_types[path]:
        return True
    where = declared[type_name][1]
    reporter.error(
        f"component type `{type_name}` is declared in `{where}`, which this file does not import; "
        f"add an `import` of it",
        span,
    )
    return False


def _file_functions(spec: ast.SpecFile, reporter: Reporter) -> dict[str, ast.FnDecl]:
    functions: dict[str, ast.FnDecl] = {}
    for fn in spec.functions:
        if fn.name in functions:
            reporter.error(f"function `{fn.name}` is declared twice", fn.span,
                           notes=[("first declared here", functions[fn.name].span)])
        functions[fn.name] = fn
    return functions


_STATEMENT_LISTS = {
    ast.Equation: "equations", ast.Init: "inits", ast.Relation: "relations",
    ast.Assert: "asserts", ast.Goal: "goals", ast.Tear: "tears",
}


def _inherit(ctype: ComponentType, base: ComponentType) -> None:
    for attr in ("params", "consts", "vars", "poles", "instances", "functions"):
        getattr(ctype, attr).update(getattr(base, attr))
    for attr in _STATEMENT_LISTS.values():
        getattr(ctype, attr).extend(getattr(base, attr))
    ctype.simulate = base.simulate


def _add_own(ctype: ComponentType, comp: ast.Component, reporter: Reporter) -> None:
    inherited = set(ctype.member_names())
    own: dict[str, Span] = {}
    tables = {
        ast.Param: ctype.params,
        ast.Const: ctype.consts,
        ast.Var: ctype.vars,
        ast.Pole: ctype.poles,
        ast.Instance: ctype.instances,
    }
    for stmt in comp.body:
        table = tables.get(type(stmt))
        if table is not None:
            name = stmt.name
            if name in own:
                reporter.error(f"`{name}` is declared twice in `{comp.name}`", stmt.span,
                               notes=[("first declared here", own[name])])
                continue
            if name in builtins.CONSTANTS:
                reporter.error(f"`{name}` is a built-in constant; choose another name", stmt.span)
                continue
            if name in inherited:
                if isinstance(stmt, ast.Param) and name in ctype.params:
                    own[name] = stmt.span
                    ctype.params[name] = stmt  # a redeclaration gives a new default
                    continue
                reporter.error(
                    f"`{name}` is already declared in `{comp.extends}`; only a parameter may be "
                    "declared again, to give it a new default",
                    stmt.span,
                )
                continue
            own[name] = stmt.span
            table[name] = stmt
        elif isinstance(stmt, ast.FnDecl):
            if stmt.name in builtins.FUNCTIONS or stmt.name in builtins.SOURCES:
                reporter.error(f"`{stmt.name}` is a built-in function; choose another name",
                               stmt.span)
            ctype.functions[stmt.name] = stmt
        elif type(stmt) in _STATEMENT_LISTS:
            getattr(ctype, _STATEMENT_LISTS[type(stmt)]).append(stmt)
        elif isinstance(stmt, ast.Simulate):
            if ctype.simulate is not None and ctype.simulate in comp.body:
                reporter.error("a component has at most one `simulate` block", stmt.span)
            ctype.simulate = stmt


# ---- checking one component type -------------------------------------------------------------

# What an expression may name, by where it stands.
_DYNAMIC = frozenset({"param", "const", "var"})
_STATIC = frozenset({"param", "const"})


class _Checker:
    def __init__(self, program, ctype, visible_types, declared, reporter):
        self.program = program
        self.ctype = ctype
        self.visible_types = visible_types
        self.declared = declared
        self.reporter = reporter
        self.own = set(map(id, ctype.decl.body))
        self.dimensions = DimensionChecker(self._unit_of, reporter)

    def owned(self, stmt) -> bool:
        """Inherited statements were checked in their own component; check each place once."""
        return id(stmt) in self.own

    def run(self) -> None:
        c = self.ctype
        self._check_functions()
        for p in c.params.values():
            if self.owned(p) and p.default is not None:
                self.expr(p.default, _STATIC, "a parameter's default")
        for k in c.consts.values():
            if self.owned(k):
                self.expr(k.value, frozenset({"const"}), "a constant", allow_time=False)
        for pole in c.poles.values():
            if self.owned(pole):
                for m in pole.members:
                    self.name(m, frozenset({"var"}), "a pole")
        for inst in c.instances.values():
            if self.owned(inst):
                self._instance(inst)
        for eq in c.equations:
            if self.owned(eq):
                self._equation(eq)
        for init in c.inits:
            if self.owned(init):
                self.name(init.target, frozenset({"var"}), "`init`")
                self.expr(init.value, _STATIC, "an `init` value")
        for rel in c.relations:
            if self.owned(rel):
                self._relation(rel)
        for a in c.asserts:
            if self.owned(a):
                self.expr(a.cond, _DYNAMIC, "an assertion")
        for goal in c.goals:
            if self.owned(goal):
                self.goal(goal.inputs, goal.outputs)
        for tear in c.tears:
            if self.owned(tear):
                for n in tear.names:
                    self.name(n, frozenset({"var"}), "`tear`")
        if c.simulate is not None and self.owned(c.simulate):
            self._simulate(c.simulate)

    # ---- names and expressions ---------------------------------------------------------------

    def name(self, path: ast.Path, allowed, where: str) -> Resolved | None:
        try:
            found = lookup(self.program, self.ctype, path)
        except UnknownName as exc:
            if len(path.parts) == 1 and path.parts[0] in builtins.CONSTANTS and "const" in allowed:
                return None
            self.reporter.error(exc.message, exc.span)
            return None
        if found.kind not in allowed:
            self.reporter.error(
                f"`{path.dotted}` is a {_kind_word(found.kind)}; {where} "
                f"{_allowed_words(allowed)}",
                path.span,
            )
            return None
        return found

    def expr(self, e, allowed, where: str, allow_time: bool = True, locals_=frozenset()) -> None:
        stack = [e]
        while stack:
            node = stack.pop()
            if isinstance(node, ast.Path):
                if len(node.parts) == 1 and node.parts[0] in locals_:
                    continue
                if len(node.parts) == 1 and node.parts[0] in builtins.CONSTANTS \
                        and self.ctype.member(node.parts[0]) is None:
                    continue
                self.name(node, allowed, where)
            elif isinstance(node, ast.Time):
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
                    stack.append(node.arg)
                else:
                    self.name(node.arg, frozenset({"var"}), "`der`")
            else:
                if isinstance(node, ast.Call):
                    self._call(node)
                stack.extend(ast.children(node))

    def _call(self, call: ast.Call) -> None:
        fn = self.ctype.functions.get(call.func)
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
                return
            least, most = bounds
        n = len(call.args)
        if n < least or (most is not None and n > most):
            self.reporter.error(
                f"`{call.func}` takes {builtins.arity_text(least, most)}, but {n} "
                f"{'was' if n == 1 else 'were'} given",
                call.span,
            )

    def _check_functions(self) -> None:
        own_fns = [s for s in self.ctype.decl.body if isinstance(s, ast.FnDecl)]
        file_fns = self.program.files.files[self.ctype.file].functions
        is_first_of_file = self.ctype.decl is self.program.files.files[self.ctype.file].components[0]
        for fn in own_fns + (list(file_fns) if is_first_of_file else []):
            if len(set(fn.params)) != len(fn.params):
                self.reporter.error(f"function `{fn.name}` names a parameter twice", fn.span)
            allowed = _DYNAMIC if fn in own_fns else frozenset()
            self.expr(fn.body, allowed, f"the body of `{fn.name}`", locals_=frozenset(fn.params))
        for fn in own_fns + (list(file_fns) if is_first_of_file else []):
            cycle = _recursion(fn, self.ctype.functions)
            if cycle:
                self.reporter.error(
                    "functions are inlined, so they cannot call themselves: "
                    + " -> ".join(f"`{f}`" for f in cycle),
                    fn.span,
                )

    # ---- statements --------------------------------------------------------------------------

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
            if len(left.members) != len(right.members):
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
        self.expr(eq.lhs, _DYNAMIC, "an equation")
        self.expr(eq.rhs, _DYNAMIC, "an equation")
        self.dimensions.equation(eq)

    def _instance(self, inst: ast.Instance) -> None:
        if inst.type_name not in self.declared:
            self.reporter.error(
                f"unknown component type `{inst.type_name}`"
                + did_you_mean(inst.type_name, self.declared),
                inst.type_span,
            )
            return
        if not _check_visible(inst.type_name, inst.type_span, self.ctype.file, self.declared,
                              {self.ctype.file: self.visible_types}, self.reporter):
            return
        if inst.type_name == self.ctype.name:
            self.reporter.error(f"component `{self.ctype.name}` cannot contain itself",
                                inst.type_span)
            return
        inner = self.program.types.get(inst.type_name)
        seen = set()
        for mod in inst.modifiers:
            if mod.target.dotted in seen:
                self.reporter.error(f"`{mod.target.dotted}` is given twice", mod.target.span)
            seen.add(mod.target.dotted)
            if inner is not None:
                try:
                    found = lookup(self.program, inner, mod.target)
                except UnknownName as exc:
                    self.reporter.error(
                        exc.message.replace("unknown name", f"component `{inner.name}` has no parameter"),
                        exc.span,
                    )
                else:
                    if found.kind == "const":
                        self.reporter.error(
                            f"`{mod.target.dotted}` is a constant of `{found.owner.name}`, fixed "
                            "when compiling; only parameters can be given per instance",
                            mod.target.span,
                        )
                    elif found.kind != "param":
                        self.reporter.error(
                            f"`{mod.target.dotted}` is a {_kind_word(found.kind)} of "
                            f"`{found.owner.name}`; only parameters can be given per instance "
                            "(connect variables with an equation)",
                            mod.target.span,
                        )
            self.expr(mod.value, _STATIC, "a parameter value")

    def _relation(self, rel: ast.Relation) -> None:
        if len(rel.function.parts) < 2:
            self.reporter.error(
                f"a host function is written `{{module.func}}`, not `{{{rel.function.dotted}}}`",
                rel.function.span,
            )
        for sub in rel.subtasks:
            for p in sub.inputs + sub.outputs:
                self.name(p, frozenset({"var"}), "a subtask")
        for p in rel.inputs:
            self.name(p, _DYNAMIC, "a relation's input")
        for p in rel.outputs:
            self.name(p, frozenset({"var"}), "a relation's output")

    def goal(self, inputs, outputs) -> None:
        for p in inputs:
            self.name(p, frozenset({"param", "var"}), "a goal input")
        for p in outputs:
            self.name(p, frozenset({"param", "const", "var"}), "a goal output")

    def _simulate(self, sim: ast.Simulate) -> None:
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
        if s.name in ("method", "init"):
            choices = builtins.METHODS if s.name == "method" else builtins.INIT_MODES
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
                    self.name(item.arg, frozenset({"var"}), "`der`")
                elif isinstance(item, ast.Path):
                    self.name(item, _DYNAMIC, "`record`")
                else:
                    self.reporter.error(
                        "`record` lists variables (or `der(x)`), not expressions", item.span
                    )
            return
        if isinstance(value, tuple):
            self.reporter.error(f"`{s.name}` takes one value, not a list", s.span)
            return
        self.expr(value, _STATIC, f"the `{s.name}` setting", allow_time=False)

    def _sweep(self, sw: ast.Sweep, targets: dict) -> None:
        found = self.name(sw.target, frozenset({"param", "const", "var"}), "a sweep")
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
            self.expr(a, _STATIC, "a sweep", allow_time=False)

    # ---- units -------------------------------------------------------------------------------

    def _unit_of(self, path: ast.Path):
        try:
            found = lookup(self.program, self.ctype, path)
        except UnknownName:
            return None
        if found.kind in ("param", "const", "var"):
            return self.program.dim(found.decl)
        return None


def _allowed_words(allowed) -> str:
    if allowed == _STATIC:
        return "can only use parameters and constants"
    if allowed == frozenset({"const"}):
        return "can only use constants"
    if allowed == frozenset({"var"}):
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


# ---- parameters that need a value ------------------------------------------------------------


def unset_parameters(program: Program, root: ComponentType, given: set[str] = frozenset()):
    """Parameters without a default that nothing gives a value: [(dotted name, Param)]."""
    missing = []
    stack = [(root, "", frozenset(given))]
    while stack:
        ctype, prefix, supplied = stack.pop()
        for name, param in ctype.params.items():
            if param.default is None and name not in supplied:
                missing.append((prefix + name, param))
        for name, inst in ctype.instances.items():
            inner = program.types.get(inst.type_name)
            if inner is None or inner is ctype:
                continue
            below = {s[len(name) + 1:] for s in supplied if s.startswith(name + ".")}
            below |= {m.target.dotted for m in inst.modifiers}
            stack.append((inner, f"{prefix}{name}.", frozenset(below)))
    return sorted(missing, key=lambda m: m[0])


def load_program(path: str) -> tuple[Program, Reporter]:
    """Load, parse and resolve; raise SpecError with every error found, keep the warnings."""
    from .loader import load

    reporter = Reporter()
    files = load(path)
    program = resolve(files, reporter)
    reporter.raise_if_errors()
    return program, reporter
