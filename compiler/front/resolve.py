"""Name resolution: the parsed files become a `Program` of checked component types.

`resolve` gives each component a qualified name (its package's), merges the declarations of its
`extends` chain, finds the type of each instance as its file's packages and imports say, turns
units into dimensions and runs the checks (`check_names`, `check_statements`) on each type. What
a resolved program is, and what a dotted path in it names, is in `program`; the other passes
import those names from here.
"""

from __future__ import annotations

from . import syntax as ast
from ..diagnostics import Reporter, Span, did_you_mean
from .checks.check_names import CheckContext, DeclarationChecker, ExpressionChecker
from .checks.check_statements import SimulateChecker, StatementChecker
from .checks.check_types import TypeChecker
from .loader import LoadedFiles, load
from .program import ComponentType, Program, Resolved, UnknownName, base_name, lookup
from .units import dimension_of

__all__ = ["ComponentType", "Program", "Resolved", "UnknownName", "base_name", "load_program",
           "lookup", "resolve"]


class _Scope:
    """What a component type's or a file-level function's name means in one file: its own
    package first, then the packages of the files it imports; a qualified name always."""

    def __init__(self, files: LoadedFiles, path: str, file_functions):
        self.path = path
        self.package = files.files[path].package
        self.own: dict[str, str] = {}  # short name -> qualified, in the file's own package
        self.other: dict[str, list[str]] = {}  # short name -> qualified, in other packages
        self.visible: set[str] = set()  # qualified names
        self.functions: dict[str, ast.FnDecl] = {}
        self.ambiguous_functions: dict[str, list[str]] = {}
        order = files.visible_files(path)
        for p in order:
            f = files.files[p]
            for c in f.components:
                q = f.qualified(c.name)
                self.visible.add(q)
                if f.package == self.package:
                    self.own.setdefault(c.name, q)
                elif q not in self.other.setdefault(c.name, []):
                    self.other[c.name].append(q)
        by_short: dict[str, list[str]] = {}
        for p in reversed(order):  # nearest last, so that a file's own functions win
            f = files.files[p]
            for name, fn in file_functions[p].items():
                q = f.qualified(name)
                self.functions[q] = fn
                if f.package == self.package:
                    self.functions[name] = fn
                elif q not in by_short.setdefault(name, []):
                    by_short[name].append(q)
        for name, qualified in by_short.items():
            if name in self.functions and self.functions[name] in [self.functions[q]
                                                                   for q in qualified]:
                continue
            if name in self.functions:
                continue  # the file's own package wins
            if len(qualified) == 1:
                self.functions[name] = self.functions[qualified[0]]
            else:
                self.ambiguous_functions[name] = sorted(qualified)

    def type(self, name: str, span, declared, reporter: Reporter, where: str = "") -> str | None:
        """The qualified name of a type name as written here, or None (and an error)."""
        if name in self.own:
            return self.own[name]
        candidates = self.other.get(name, [])
        if len(candidates) == 1:
            return candidates[0]
        if candidates:
            reporter.error(
                f"`{name}` is declared in {len(candidates)} imported packages; write its "
                "qualified name: " + ", ".join(f"`{q}`" for q in sorted(candidates)), span)
            return None
        if name in self.visible:
            return name
        hidden = [q for q in declared if q == name or q.rpartition(".")[2] == name]
        if hidden:
            where = declared[hidden[0]][1]
            reporter.error(
                f"component type `{name}` is declared in `{where}`, which this file does not "
                "import; add an `import` of it", span)
            return None
        known = sorted(self.own) + sorted(self.other) + sorted(self.visible)
        reporter.error(f"unknown component type `{name}`{where}" + did_you_mean(name, known),
                       span)
        return None


def resolve(files: LoadedFiles, reporter: Reporter) -> Program:
    """The program of the loaded files, every error and warning found given to `reporter`."""
    declared: dict[str, tuple[ast.Component, str]] = {}  # qualified name -> (declaration, file)
    for path, spec in files.files.items():
        for comp in spec.components:
            qualified = spec.qualified(comp.name)
            if qualified in declared:
                first = declared[qualified][0]
                where = f" in package `{spec.package}`" if spec.package else ""
                reporter.error(
                    f"component `{comp.name}` is declared twice{where}",
                    comp.span,
                    notes=[("first declared here", first.span)],
                )
                continue
            declared[qualified] = (comp, path)

    file_functions = {path: _file_functions(spec, reporter) for path, spec in files.files.items()}
    scopes = {path: _Scope(files, path, file_functions) for path in files.files}
    program = Program(files, {}, {})

    def build(name: str) -> ComponentType | None:
        if name in program.types:
            return program.types[name]
        comp, path = declared[name]
        ctype = ComponentType(name, comp, path)
        ctype.functions.update(scopes[path].functions)
        building.append(name)
        if comp.extends is not None:
            base_name_ = scopes[path].type(comp.extends, comp.extends_span, declared, reporter,
                                           " after `extends`")
            if base_name_ in building:
                cycle = building[building.index(base_name_):] + [base_name_]
                reporter.error("`extends` cycle: " + " -> ".join(f"`{c}`" for c in cycle),
                               comp.extends_span)
            elif base_name_ is not None:
                base = build(base_name_)
                if base is not None:
                    _inherit(ctype, base)
        building.pop()
        _add_own(ctype, comp, reporter)
        program.types[name] = ctype
        return ctype

    building: list[str] = []
    for name in declared:
        build(name)

    for ctype in program.types.values():  # each instance's type, where it is declared
        scope = scopes[ctype.file]
        for stmt in ctype.decl.body:
            if isinstance(stmt, ast.Instance):
                qualified = scope.type(stmt.type_name, stmt.type_span, declared, reporter)
                if qualified is not None:
                    program.instance_types[id(stmt)] = qualified

    for ctype in program.types.values():
        for table in (ctype.params, ctype.consts, ctype.vars):
            for decl in table.values():
                if id(decl) not in program.dims:
                    program.dims[id(decl)] = dimension_of(decl.unit, reporter) if decl.unit else None
        _check(program, ctype, scopes[ctype.file], reporter)
    _check_containment(program, reporter)
    return program


def _check_containment(program: Program, reporter: Reporter) -> None:
    """A component may not contain itself through its instances: flattening would not end."""
    state: dict[str, int] = {}  # 1 while on the path, 2 when done

    def visit(name: str, path: list[tuple[str, ast.Instance]]) -> None:
        state[name] = 1
        for inst in program.types[name].instances.values():
            inner = program.instance_types.get(id(inst))
            if inner is None:
                continue
            if inner == name:  # declared in its own body: reported where it is resolved
                if not any(s is inst for s in program.types[name].decl.body):
                    reporter.error(f"component `{name}` contains itself: it inherits the "
                                   f"instance `{inst.name}` of type `{name}`", inst.type_span)
                continue
            if state.get(inner) == 1:
                names = [n for n, _ in path] + [name, inner]
                start = names.index(inner)
                reporter.error(
                    "components contain each other: "
                    + " -> ".join(f"`{n}`" for n in names[start:]),
                    inst.type_span,
                )
            elif inner not in state:
                visit(inner, path + [(name, inst)])
        state[name] = 2

    for name in program.types:
        if name not in state:
            visit(name, [])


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
    ast.Assert: "asserts", ast.Goal: "goals", ast.Tear: "tears", ast.StateHint: "state_hints",
    ast.Connect: "connects",
    ast.For: "loops", ast.Initial: "initials", ast.When: "whens",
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
            ctype.functions[stmt.name] = stmt
        elif type(stmt) in _STATEMENT_LISTS:
            getattr(ctype, _STATEMENT_LISTS[type(stmt)]).append(stmt)
        elif isinstance(stmt, ast.Simulate):
            if ctype.simulate is not None and ctype.simulate in comp.body:
                reporter.error("a component has at most one `simulate` block", stmt.span)
            ctype.simulate = stmt


def _check(program: Program, ctype: ComponentType, scope: _Scope, reporter: Reporter) -> None:
    """The checks of one component type, in the order that its messages come in."""
    ctx = CheckContext(program, ctype, scope.ambiguous_functions, reporter)
    expressions = ExpressionChecker(ctx)
    DeclarationChecker(ctx, expressions).check()
    StatementChecker(ctx, expressions).check()
    SimulateChecker(ctx, expressions).check()
    TypeChecker(ctx).check()


def load_program(path: str, lib=(), read=None) -> tuple[Program, Reporter]:
    """Load (packages from the library path that starts with the directories `lib`; each file
    read by `read`, as `load` says), parse and resolve; raise SpecError with every error found,
    keep the warnings."""
    reporter = Reporter()
    files = load(path, lib, read)
    program = resolve(files, reporter)
    reporter.raise_if_errors()
    return program, reporter
