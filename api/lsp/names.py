"""What a name at a place of a document means: a member (through dotted names, `sv.nf.R2.q`), a
component type, a package, a file-level or component function, a built-in.

It reads the tokens of the document's current text, so that it works while the text is being
typed, and looks names up in the last program that resolved (`compiler.front.program.lookup`,
the one place that says what a dotted path names).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

from ..compiler.diagnostics import Span
from ..compiler.front import builtins, library
from ..compiler.front import syntax as ast
from ..compiler.front.program import ComponentType, Program, UnknownName, lookup

# tokens after which a name starts a statement
_STATEMENT_START = {None, "SEMICOLON", "LBRACE", "RBRACE"}
# keywords that are built-in functions
KEYWORD_FUNCTIONS = {"der": "der(x): the time derivative of x",
                     "noEvent": "noEvent(expr): expr without watching its relations for events",
                     "sample": "sample(start, interval): true at start + k*interval",
                     "initial": "initial(): true at the start of a run only",
                     "reinit": "reinit(x, value): in a `when` body, restart the state x at value",
                     "terminate": "terminate(\"why\"): in a `when` body, end the run"}


@dataclass(frozen=True)
class Target:
    kind: str  # param, const, var, pole, instance, type, package, function, builtin
    name: str  # as written at the place (dotted), or the qualified type, the package
    decl: object = None  # the declaration (AST node); for a type its ComponentType
    owner: ComponentType | None = None  # the type that declares a member
    span: Span | None = None  # where it is declared
    file: str | None = None  # the file of a type or a package
    parts: tuple[str, ...] = ()  # the dotted path, from the enclosing component
    component: ComponentType | None = None  # the component the place is in

    @property
    def is_member(self) -> bool:
        return self.kind in ("param", "const", "var", "pole", "instance")


@dataclass(frozen=True)
class Place:
    """A cursor in a document, with what the document's tokens say around it."""

    tokens: list
    index: int  # of the token at the cursor
    program: Program
    file: str  # the document's path
    package: str


def component_spans(tokens: list) -> list[tuple[str, int, int]]:
    """(name, index of its `component` token, index of its closing brace) of each component."""
    out = []
    for k, tok in enumerate(tokens):
        if tok.type != "COMPONENT" or k + 1 >= len(tokens):
            continue
        depth, end = 0, len(tokens) - 1
        for j in range(k + 1, len(tokens)):
            if tokens[j].type == "LBRACE":
                depth += 1
            elif tokens[j].type == "RBRACE":
                depth -= 1
                if depth == 0:
                    end = j
                    break
        out.append((str(tokens[k + 1]), k, end))
    return out


def package_of(tokens: list) -> str:
    if tokens[:1] and tokens[0].type == "PACKAGE":
        return "".join(str(t) for t in tokens[1:] if t.type in ("NAME", "DOT")
                       and t.end_pos <= _first(tokens, "SEMICOLON"))
    return ""


def _first(tokens: list, kind: str) -> int:
    return next((t.start_pos for t in tokens if t.type == kind), 1 << 60)


def token_index(tokens: list, line: int, column: int) -> int | None:
    """The token at a cursor (1-based), a name preferred where the cursor touches two."""
    found = None
    for k, tok in enumerate(tokens):
        if tok.line > line:
            break
        if tok.line == line and tok.column <= column <= tok.end_column:
            if found is None or tok.type == "NAME":
                found = k
    return found


def enclosing(program: Program, tokens: list, package: str, index: int) -> ComponentType | None:
    for name, start, end in component_spans(tokens):
        if start <= index <= end:
            qualified = f"{package}.{name}" if package else name
            return program.types.get(qualified)
    return None


def path_before(tokens: list, index: int) -> tuple[list[str], int]:
    """The dotted names up to the token at `index` (`sv`, `nf`, `R2` for the `R2` of
    `sv.nf.R2.q`) and the index of its first token; indices such as `s[3].p` skipped."""
    parts, k = [str(tokens[index])], index
    while k >= 2 and tokens[k - 1].type == "DOT":
        j = k - 2
        if tokens[j].type == "RSQB":
            depth = 0
            while j >= 0:
                depth += tokens[j].type == "RSQB"
                depth -= tokens[j].type == "_LSUB"
                if depth == 0:
                    break
                j -= 1
            j -= 1
        if j < 0 or tokens[j].type != "NAME":
            break
        parts.insert(0, str(tokens[j]))
        k = j
    return parts, k


def path_after(tokens: list, index: int) -> list[str]:
    """The dotted names from the token at `index` to the end of its path."""
    parts, k = [str(tokens[index])], index
    while k + 2 < len(tokens) and tokens[k + 1].type == "DOT" and tokens[k + 2].type == "NAME":
        parts.append(str(tokens[k + 2]))
        k += 2
    return parts


def local_names(tokens: list) -> set[int]:
    """Indices of the names bound inside a statement rather than declared by a component: a
    `fn`'s parameters in its body, the index of a `for` (or a reduction) inside it."""
    bound = set()
    for k, tok in enumerate(tokens):
        if tok.type == "FN":
            end = _next(tokens, k, "SEMICOLON")
            opening = _next(tokens, k, "LPAR")
            names = {str(t) for t in tokens[opening:_next(tokens, opening, "RPAR")]
                     if t.type == "NAME"}
            bound |= {j for j in range(opening, end) if tokens[j].type == "NAME"
                      and str(tokens[j]) in names}
        elif tok.type == "FOR" and k + 1 < len(tokens):
            name = str(tokens[k + 1])
            start, end = _scope_of_for(tokens, k)
            bound |= {j for j in range(start, end) if tokens[j].type == "NAME"
                      and str(tokens[j]) == name}
    return bound


def _next(tokens: list, k: int, kind: str) -> int:
    return next((j for j in range(k, len(tokens)) if tokens[j].type == kind), len(tokens))


def _scope_of_for(tokens: list, k: int) -> tuple[int, int]:
    """The tokens a `for` binds its index in: its braces, or a reduction's parentheses."""
    depth = 0
    for j in range(k - 1, -1, -1):  # an unclosed `(` before it: a reduction
        kind = tokens[j].type
        if kind in ("RPAR",):
            depth += 1
        elif kind == "LPAR":
            if depth == 0:
                return j, _closing(tokens, j, "LPAR", "RPAR")
            depth -= 1
        elif kind in ("SEMICOLON", "LBRACE", "RBRACE"):
            break
    opening = _next(tokens, k, "LBRACE")
    return k, _closing(tokens, opening, "LBRACE", "RBRACE")


def _closing(tokens: list, k: int, opening: str, closing: str) -> int:
    depth = 0
    for j in range(k, len(tokens)):
        depth += (tokens[j].type == opening) - (tokens[j].type == closing)
        if depth == 0:
            return j + 1
    return len(tokens)


def statement_start(tokens: list, index: int) -> int:
    """The index of the first token of the statement that holds `index`."""
    k = index
    while k > 0 and tokens[k - 1].type not in ("SEMICOLON", "LBRACE", "RBRACE"):
        k -= 1
    return k


def modifier_type(program: Program, ctype: ComponentType, tokens: list, start: int,
                  package: str):
    """The type of the instance whose modifier list `(R = 1, ...)` holds the path starting at
    `start`, or None where the path is no modifier's target. An instance being written, not
    yet in the program, by the type its statement names."""
    if start == 0 or tokens[start - 1].type not in ("LPAR", "COMMA"):
        return None
    depth, j = 0, start - 1
    while j >= 0:
        kind = tokens[j].type
        if kind == "RPAR":
            depth += 1
        elif kind == "LPAR":
            if depth == 0:
                break
            depth -= 1
        elif kind in ("SEMICOLON", "LBRACE", "RBRACE"):
            return None
        j -= 1
    if j < 2 or tokens[j - 1].type != "NAME":
        return None
    first = statement_start(tokens, j - 1)
    if first == j - 1:
        return None  # a call, not an instance
    instance = ctype.instances.get(str(tokens[j - 1]))
    if instance is not None:
        return program.type_of(instance)
    written = tokens[first:j - 1]
    if not all(t.type in ("NAME", "DOT") for t in written):
        return None
    return resolve_type(program, "".join(str(t) for t in written), package)


def resolve_type(program: Program, name: str, package: str) -> ComponentType | None:
    """The component type a type name written in a file of `package` names."""
    own = f"{package}.{name}" if package else name
    if own in program.types:
        return program.types[own]
    if name in program.types:
        return program.types[name]
    matches = [t for q, t in program.types.items() if q.rpartition(".")[2] == name]
    return matches[0] if len(matches) == 1 else None


def is_type_position(tokens: list, start: int, end: int) -> bool:
    """Whether the path of tokens[start..end] is a type: after `extends`, after `component`, or
    an instance declaration's type (a statement `Type name ...`)."""
    before = tokens[start - 1].type if start > 0 else None
    after = tokens[end + 1].type if end + 1 < len(tokens) else None
    return before in ("EXTENDS", "COMPONENT") or (before in _STATEMENT_START and after == "NAME")


def target_at(place: Place) -> Target | None:
    tokens, k, program = place.tokens, place.index, place.program
    tok = tokens[k]
    if tok.type in ("DER", "NOEVENT", "SAMPLE", "INITIAL", "REINIT", "TERMINATE") and \
            k + 1 < len(tokens) and tokens[k + 1].type == "LPAR":
        return Target("builtin", str(tok))
    if tok.type == "STRING" and tokens[statement_start(tokens, k)].type == "IMPORT":
        file = os.path.normpath(os.path.join(os.path.dirname(place.file), str(tok)[1:-1]))
        return Target("package", str(tok)[1:-1], file=file) if os.path.isfile(file) else None
    if tok.type != "NAME":
        return None
    parts, start = path_before(tokens, k)
    whole = path_after(tokens, start)
    end = start + 2 * (len(whole) - 1)
    statement = statement_start(tokens, start)
    if tokens[statement].type in ("IMPORT", "PACKAGE"):
        return _package(program, ".".join(parts))
    component = enclosing(program, tokens, place.package, k)
    if is_type_position(tokens, start, end):
        ctype = resolve_type(program, ".".join(parts), place.package) \
            if len(parts) == len(whole) or tokens[start - 1].type != "COMPONENT" else None
        if ctype is None and len(parts) < len(whole):
            return _package(program, ".".join(parts))
        if ctype is not None:
            return Target("type", ctype.name, ctype, None, ctype.decl.span, ctype.file, (),
                          component)
        return None
    if component is None:
        return _function(program, None, place, parts)
    if k in local_names(tokens):
        return None
    scope = modifier_type(program, component, tokens, start, place.package) or component
    try:
        found = lookup(program, scope, ast.Path(tuple(parts), None))
    except UnknownName:
        return _function(program, component, place, parts)
    return Target(found.kind, ".".join(parts), found.decl, found.owner, found.decl.span,
                  found.owner.file, tuple(parts) if scope is component else (), component)


def _package(program: Program, name: str) -> Target | None:
    file = program.files.packages.get(name) or library.find(name, program.files.library)
    return Target("package", name, None, None, None, file) if file else None


def _function(program: Program, component: ComponentType | None, place: Place,
              parts: list[str]) -> Target | None:
    name = ".".join(parts)
    tokens, k = place.tokens, place.index
    if component is not None and name in component.functions:
        fn = component.functions[name]
        return Target("function", name, fn, None, fn.span, fn.span.file, (), component)
    called = k + 1 < len(tokens) and tokens[k + 1].type == "LPAR"
    if len(parts) == 1 and (builtins.arity(name) is not None or name in builtins.CONSTANTS
                            or name in builtins.REDUCTIONS) and (called or
                                                                 name in builtins.CONSTANTS):
        return Target("builtin", name)
    return _package(program, name)  # the start of a qualified type name: `electrical.`
