"""The resolved program: its component types, and what a dotted path names in one of them.

`resolve` builds a `Program`; the checks and every later pass look names up through `lookup`, so
there is one place that says what a dotted path means.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from . import builtins
from . import syntax as ast
from ..diagnostics import Span, did_you_mean, error
from .loader import LoadedFiles
from .units import Dim

MEMBER_KINDS = ("param", "const", "var", "pole", "instance")


@dataclass
class ComponentType:
    name: str  # qualified: `hydraulics.Resistor`; in the root package the short name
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
    state_hints: list[ast.StateHint] = field(default_factory=list)
    connects: list[ast.Connect] = field(default_factory=list)
    loops: list[ast.For] = field(default_factory=list)
    initials: list[ast.Initial] = field(default_factory=list)
    whens: list[ast.When] = field(default_factory=list)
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

    @property
    def short(self) -> str:
        return self.name.rpartition(".")[2]


@dataclass
class Program:
    files: LoadedFiles
    types: dict[str, ComponentType]  # by qualified name
    dims: dict[int, Dim | None]  # id(declaration) -> dimension of its unit
    instance_types: dict[int, str] = field(default_factory=dict)  # id(Instance) -> qualified
    variants: dict[str, object] = field(default_factory=dict)  # elaborated roots, by name

    def component(self, name: str | None) -> ComponentType:
        """The component a command works on: by its short (when unique) or qualified name, or
        the last one of the main file."""
        main = self.files.files[self.files.main]
        if name is None:
            if not main.components:
                raise error(f"`{self.files.main}` declares no component")
            return self.types[main.qualified(main.components[-1].name)]
        if name in self.types:
            return self.types[name]
        matches = sorted(q for q in self.types if q.rpartition(".")[2] == name)
        if len(matches) == 1:
            return self.types[matches[0]]
        if matches:
            raise error(f"`{name}` is declared in several packages; write one of "
                        + ", ".join(f"`{m}`" for m in matches))
        raise error(
            f"no component named `{name}` in `{self.files.main}` or its imports"
            + did_you_mean(name, list(self.types) + [q.rpartition(".")[2] for q in self.types])
        )

    def type_of(self, inst: ast.Instance) -> ComponentType | None:
        """The component type of an instance, as its file's packages and imports resolve it."""
        name = self.instance_types.get(id(inst))
        return self.types.get(name) if name is not None else None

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


def base_name(part: str) -> str:
    """The declared name of a path part: `s` of `s[3]`."""
    return part.partition("[")[0]


def lookup(program: Program, ctype: ComponentType, path: ast.Path) -> Resolved:
    """What a dotted path names, seen from inside `ctype`; UnknownName if nothing. Indices are
    not looked at: `s[3].p` names what `s.p` names, an element."""
    owner = ctype
    found = owner.member(base_name(path.parts[0]))
    if found is None:
        raise UnknownName(
            f"unknown name `{path.parts[0]}`" + did_you_mean(path.parts[0], _visible(owner)),
            path.span,
        )
    for index, part in enumerate(path.parts[1:], start=1):
        kind, decl = found
        part = base_name(part)
        prefix = ".".join(path.parts[:index])
        if kind != "instance":
            raise UnknownName(f"`{prefix}` is a {kind_word(kind)}; it has no member `{part}`", path.span)
        inner = program.type_of(decl)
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
    """The names a message may suggest for an unknown one."""
    return ctype.member_names() + list(builtins.CONSTANTS)


def kind_word(kind: str) -> str:
    """A member kind as a message says it: `parameter` for "param"."""
    return {
        "param": "parameter",
        "const": "constant",
        "var": "variable",
        "pole": "pole",
        "instance": "component instance",
    }[kind]
