"""Completion: the members after `instance.`, the component types of a package after `pkg.`,
the parameters in an instance's modifier list (`Resistor r(` offers `R`, `T_ref`, ...), the
packages on the library path after `import`, units inside a unit's `[ ]`, and elsewhere the
keywords, the built-ins, the component's own members and the component types."""

from __future__ import annotations

from lsprotocol import types

from ..compiler.front import builtins, library
from ..compiler.front.program import ComponentType
from ..compiler.front.syntax_errors import KEYWORDS, NEW_KEYWORDS, V3_KEYWORDS
from ..compiler.front.units import UNITS
from .documents import Documents
from .hover import declaration, signature
from .names import (KEYWORD_FUNCTIONS, Place, enclosing, modifier_type, package_of,
                    statement_start, target_at)

_KINDS = {"param": types.CompletionItemKind.Property, "const": types.CompletionItemKind.Constant,
          "var": types.CompletionItemKind.Variable, "pole": types.CompletionItemKind.Interface,
          "instance": types.CompletionItemKind.Field}


def complete(documents: Documents, analysis, path: str, where: types.Position):
    line, column = where.line + 1, where.character + 1
    tokens = [t for t in documents.tokens(path)
              if (t.end_line, t.end_column) <= (line, column)]
    lines = (documents.text(path) or "").split("\n")
    before = lines[where.line][:where.character] if where.line < len(lines) else ""
    if _in_unit(before):
        return _items([(u, types.CompletionItemKind.Unit, "unit") for u in UNITS])
    program = analysis.program if analysis is not None else None
    if tokens and tokens[-1].type != "SEMICOLON" \
            and tokens[statement_start(tokens, len(tokens) - 1)].type == "IMPORT":
        return _packages(program)
    if program is None:
        return _items(_keywords())
    package = package_of(documents.tokens(path))
    # the word being typed is not part of what it completes
    if tokens and tokens[-1].type == "NAME" and (tokens[-1].end_line, tokens[-1].end_column) \
            == (line, column):
        tokens = tokens[:-1]
    if tokens and tokens[-1].type == "DOT" and len(tokens) >= 2:
        return _after_dot(Place(tokens, len(tokens) - 2, program, path, package))
    component = enclosing(program, tokens + [_Sentinel()], package, len(tokens))
    if component is not None and tokens and tokens[-1].type in ("LPAR", "COMMA"):
        inner = modifier_type(program, component, tokens + [_Sentinel()], len(tokens), package)
        if inner is not None:
            return _items([(n, types.CompletionItemKind.Property,
                            declaration("param", d)) for n, d in inner.params.items()])
    items = _keywords() + _builtins()
    if component is not None:
        items += _members(component)
    items += [(q.rpartition(".")[2] if q.rpartition(".")[0] == package else q,
               types.CompletionItemKind.Class, f"component {q}") for q in program.types]
    return _items(items)


class _Sentinel:
    """A token that stands for the cursor at the end of the tokens before it."""

    type = "CURSOR"


def _in_unit(before: str) -> bool:
    """Whether the cursor is inside a unit's brackets: a `[` with a space before it, after a
    name, a number or a bracket, and not closed since."""
    opening = before.rfind("[")
    if opening < 1 or "]" in before[opening:] or before[opening - 1] not in " \t":
        return False
    head = before[:opening].rstrip()
    return bool(head) and (head[-1].isalnum() or head[-1] in "_)]")


def _after_dot(place: Place):
    found = target_at(place)
    if found is None:
        return _items([])
    if found.kind == "instance":
        inner = place.program.type_of(found.decl)
        return _items(_members(inner) if inner is not None else [])
    if found.kind == "package":
        prefix = found.name + "."
        return _items([(q[len(prefix):], types.CompletionItemKind.Class, f"component {q}")
                       for q in place.program.types if q.startswith(prefix)])
    return _items([])


def _members(ctype: ComponentType):
    out = []
    for name in ctype.member_names():
        kind, decl = ctype.member(name)
        out.append((name, _KINDS[kind], declaration(kind, decl)))
    return out


def _packages(program):
    path = program.files.library if program is not None else library.search_path()
    return _items([(name, types.CompletionItemKind.Module, file)
                   for name, file in library.packages(path)])


def _keywords():
    return [(k, types.CompletionItemKind.Keyword, "keyword")
            for k in sorted(KEYWORDS | NEW_KEYWORDS | V3_KEYWORDS)]


def _builtins():
    out = []
    for name in sorted(set(builtins.FUNCTIONS) | set(builtins.SOURCES) | set(builtins.TABLES)
                       | set(builtins.EVENT_FUNCTIONS)):
        out.append((name, types.CompletionItemKind.Function, signature(name,
                                                                       *builtins.arity(name))))
    out += [(name, types.CompletionItemKind.Constant, f"{name} = {value!r}")
            for name, value in builtins.CONSTANTS.items()]
    return out + [(k, types.CompletionItemKind.Function, KEYWORD_FUNCTIONS[k].partition(":")[0])
                  for k in KEYWORD_FUNCTIONS if k not in KEYWORDS | NEW_KEYWORDS]


def _items(entries) -> types.CompletionList:
    seen, items = set(), []
    for label, kind, detail in entries:
        if label not in seen:
            seen.add(label)
            items.append(types.CompletionItem(label, kind=kind, detail=detail))
    return types.CompletionList(is_incomplete=False, items=items)
