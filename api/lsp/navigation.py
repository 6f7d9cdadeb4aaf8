"""Going from a name to what it names and back: definition, references, rename, the outline of
a document and the symbols of the workspace."""

from __future__ import annotations

import re

from lsprotocol import types

from ..compiler.diagnostics import Reporter, SpecError
from ..compiler.front import syntax as ast
from ..compiler.front.loader import load
from ..compiler.front.resolve import resolve
from ..compiler.front.syntax_errors import KEYWORDS, NEW_KEYWORDS, V3_KEYWORDS
from .documents import Documents, location, position, span_range, token_range, uri_of
from .names import (Place, Target, component_spans, local_names, package_of, target_at,
                    token_index)

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
RENAMED = ("param", "const", "var", "pole", "instance")


def place_at(documents: Documents, analysis, path: str, where: types.Position) -> Place | None:
    if analysis is None or analysis.program is None:
        return None
    tokens = documents.tokens(path)
    index = token_index(tokens, where.line + 1, where.character + 1)
    if index is None:
        return None
    return Place(tokens, index, analysis.program, path, package_of(tokens))


def definition(documents: Documents, analysis, path: str, where: types.Position):
    place = place_at(documents, analysis, path, where)
    found = target_at(place) if place is not None else None
    if found is None:
        return None
    if found.kind == "package" or (found.span is None and found.file):
        return types.Location(uri_of(found.file), types.Range(types.Position(0, 0),
                                                              types.Position(0, 0)))
    if found.span is None:
        return None
    return location(found.span)


# ---- references and rename --------------------------------------------------------------------


def _same(a: Target, b: Target) -> bool:
    if a.kind == "type" or b.kind == "type":
        return a.kind == b.kind and a.name == b.name
    if a.kind == "package" or b.kind == "package":
        return a.kind == b.kind and a.file == b.file
    return a.decl is not None and a.decl is b.decl


def programs(server) -> list:
    """A resolved program for each file of the workspace and each open document: the open
    documents' analyses, the other files loaded and resolved here and kept while none of
    their files changes (their parses are the documents' cache's, so that one declaration is
    one object in every program)."""
    found = {a.path: a.program for a in server.resolved.values()}
    covered = {f for program in found.values() for f in program.files.files}
    for file in server.workspace_files():
        if file not in covered:
            program = index(server, file)
            if program is not None:
                found[file] = program
                covered |= set(program.files.files)
    return list(found.values())


def index(server, file: str):
    """The resolved program of a workspace file, kept while none of its files changes; None
    where it does not load."""
    documents, kept = server.documents, server.workspace_programs
    program, stamps = kept.get(file, (None, {}))
    if program is None or any(documents.stamp(f) != s for f, s in stamps.items()):
        try:
            files = load(file, server.lib, documents.read)
        except SpecError:
            kept.pop(file, None)
            return None
        program = resolve(files, Reporter())
        kept[file] = program, {f: documents.stamp(f) for f in files.files}
    return program


def occurrences(server, wanted: Target) -> list[types.Location]:
    """Every place in the workspace's files where a name means `wanted`."""
    out, done = [], set()
    for program in programs(server):
        for file in program.files.files:
            if file in done:
                continue
            done.add(file)
            tokens = server.documents.tokens(file)
            package = package_of(tokens)
            local = local_names(tokens)
            for k, tok in enumerate(tokens):
                if tok.type != "NAME" or str(tok) != _last(wanted) or k in local:
                    continue
                found = target_at(Place(tokens, k, program, file, package))
                if found is not None and _same(found, wanted):
                    out.append(types.Location(uri_of(file), token_range(tok)))
    return out


def _last(found: Target) -> str:
    return found.name.rpartition(".")[2]


def references(server, path: str, where: types.Position, include_declaration: bool):
    place = place_at(server.documents, server.latest(path), path, where)
    wanted = target_at(place) if place is not None else None
    if wanted is None:
        return []
    found = occurrences(server, wanted)
    if not include_declaration and wanted.span is not None:
        declared = location(wanted.span)
        found = [f for f in found if (f.uri, f.range.start) != (declared.uri, declared.range.start)]
    return found


def prepare_rename(documents: Documents, analysis, path: str, where: types.Position):
    place = place_at(documents, analysis, path, where)
    found = target_at(place) if place is not None else None
    if found is None or found.kind not in RENAMED:
        return None
    return token_range(place.tokens[place.index])


def rename(server, path: str, where: types.Position, new_name: str):
    place = place_at(server.documents, server.latest(path), path, where)
    found = target_at(place) if place is not None else None
    if found is None or found.kind not in RENAMED:
        return None
    if not _NAME.fullmatch(new_name) or new_name in KEYWORDS | NEW_KEYWORDS | V3_KEYWORDS:
        raise ValueError(f"`{new_name}` is not a name a spec can declare")
    changes: dict[str, list[types.TextEdit]] = {}
    for loc in occurrences(server, found):
        changes.setdefault(loc.uri, []).append(types.TextEdit(loc.range, new_name))
    return types.WorkspaceEdit(changes=changes)


# ---- symbols ----------------------------------------------------------------------------------

_KINDS = {ast.Param: types.SymbolKind.Property, ast.Const: types.SymbolKind.Constant,
          ast.Var: types.SymbolKind.Variable, ast.Pole: types.SymbolKind.Interface,
          ast.Instance: types.SymbolKind.Object, ast.FnDecl: types.SymbolKind.Function}


def _detail(decl) -> str:
    if isinstance(decl, ast.Instance):
        return decl.type_name
    unit = getattr(decl, "unit", None)
    kind = {ast.Param: "param", ast.Const: "const", ast.Pole: "pole", ast.FnDecl: "fn"}.get(
        type(decl), "discrete" if getattr(decl, "discrete", False) else "var")
    return kind + (f" [{unit.text}]" if unit is not None else "")


def _members(component: ast.Component):
    return [s for s in component.body if type(s) in _KINDS]


def document_symbols(documents: Documents, path: str) -> list[types.DocumentSymbol]:
    spec = documents.parsed(path)
    if spec is None:
        return []
    tokens = documents.tokens(path)
    ranges = {name: (tokens[start], tokens[end]) for name, start, end in component_spans(tokens)}
    out = []
    for comp in spec.components:
        first, last = ranges.get(comp.name, (None, None))
        selection = span_range(comp.span)
        whole = types.Range(position(first.line, first.column),
                            position(last.end_line, last.end_column)) if first else selection
        children = [types.DocumentSymbol(d.name, _KINDS[type(d)], span_range(d.span),
                                         span_range(d.span), detail=_detail(d))
                    for d in _members(comp)]
        out.append(types.DocumentSymbol(comp.name, types.SymbolKind.Class, whole, selection,
                                        detail=f"extends {comp.extends}" if comp.extends else
                                        "component", children=children))
    for fn in spec.functions:
        out.append(types.DocumentSymbol(fn.name, types.SymbolKind.Function, span_range(fn.span),
                                        span_range(fn.span), detail="fn"))
    return out


def workspace_symbols(documents: Documents, files: list[str], query: str):
    """The components of the workspace's files and their members whose name holds `query`
    (case ignored)."""
    wanted = query.lower()
    out = []
    for file in files:
        try:
            spec = documents.read(file)
        except SpecError:
            continue
        for comp in spec.components:
            qualified = spec.qualified(comp.name)
            if wanted in comp.name.lower():
                out.append(types.WorkspaceSymbol(location=location(comp.span), name=qualified,
                                                 kind=types.SymbolKind.Class))
            for decl in _members(comp):
                if wanted and wanted in decl.name.lower():
                    out.append(types.WorkspaceSymbol(location=location(decl.span),
                                                     name=decl.name, kind=_KINDS[type(decl)],
                                                     container_name=qualified))
    return out
