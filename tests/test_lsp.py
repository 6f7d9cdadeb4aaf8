"""`polesynth lsp`, driven as an editor drives it: a client over stdio (pytest-lsp) and one
server for the module, on the servovalve (specs/servovalve/fig4_step.spec drives the standard
library's servovalve) and library models, files with errors, a change that fixes them, and every
spec of the repository against what `polesynth check` says of it."""

from __future__ import annotations

import asyncio
import json
import os
import re
import sys
import textwrap

import pytest
import pytest_lsp
from lsprotocol import types
from pygls.uris import from_fs_path
from pygls.protocol import default_converter
from pytest_lsp import ClientServerConfig, LanguageClient, client_capabilities
from pytest_lsp.client import DEFAULT_CLIENT_FEATURES, register_lsp_features

from polesynth.compiler.front import builtins, parser

from conftest import LIBRARY, ROOT, SPECS

on_server = pytest.mark.asyncio(loop_scope="module")  # the module's one server and loop

FIG4 = SPECS / "servovalve" / "fig4_step.spec"
SERVOVALVE = LIBRARY / "servovalve" / "servovalve.spec"
ELECTRICAL = LIBRARY / "electrical.spec"


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """A workspace of two files, one importing the other."""
    folder = tmp_path_factory.mktemp("workspace")
    (folder / "parts.spec").write_text(textwrap.dedent("""\
        /// A part with a gain.
        component Part {
            param k = 1 "the gain";
            var x, u;
            x = k*u;
        }
    """))
    (folder / "main.spec").write_text(textwrap.dedent("""\
        import "parts.spec";

        component Main {
            Part p(k = 2);
            var y;
            p.u = time;
            y = p.x + p.k;
        }
    """))
    return folder


def _record_checks(client: LanguageClient, params: types.PublishDiagnosticsParams):
    client.diagnostics[params.uri] = params.diagnostics
    if params.version is not None:  # the document's own check: the version it checked
        client.checked[params.uri] = params.version


def _client() -> LanguageClient:
    """pytest-lsp's test client, which also keeps the version each document's check saw."""
    client = LanguageClient(converter_factory=default_converter)
    client.checked = {}
    register_lsp_features(client, {**DEFAULT_CLIENT_FEATURES,
                                   types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS: _record_checks})
    return client


@pytest_lsp.fixture(scope="module", config=ClientServerConfig(
    server_command=[sys.executable, "-m", "polesynth.cli", "lsp"], client_factory=_client))
async def client(lsp_client: LanguageClient, workspace):
    await lsp_client.initialize_session(types.InitializeParams(
        capabilities=client_capabilities("visual-studio-code"),
        root_uri=from_fs_path(str(workspace)),
        workspace_folders=[types.WorkspaceFolder(from_fs_path(str(workspace)), "workspace")]))
    yield
    await lsp_client.shutdown_session()


_versions: dict[str, int] = {}


async def open_document(client: LanguageClient, path, text: str | None = None):
    """Open a document and wait for its check's diagnostics; its uri."""
    uri = from_fs_path(str(path))
    client.checked.pop(uri, None)
    _versions[uri] = 1
    client.text_document_did_open(types.DidOpenTextDocumentParams(types.TextDocumentItem(
        uri, "spec", 1, path.read_text() if text is None else text)))
    await diagnostics_of(client, uri)
    return uri


async def change_document(client: LanguageClient, uri: str, text: str):
    _versions[uri] += 1
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(_versions[uri], uri),
        [types.TextDocumentContentChangeWholeDocument(text)]))
    return await diagnostics_of(client, uri)


async def diagnostics_of(client: LanguageClient, uri: str):
    while client.checked.get(uri) != _versions[uri]:
        await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    return list(client.diagnostics[uri])


def close_document(client: LanguageClient, uri: str):
    client.text_document_did_close(types.DidCloseTextDocumentParams(
        types.TextDocumentIdentifier(uri)))


def where(path, needle: str, nth: int = 0, offset: int = 0) -> types.Position:
    """The position of the nth occurrence of `needle` in the file (plus `offset` characters)."""
    text = path.read_text()
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += offset
    line = text.count("\n", 0, at)
    return types.Position(line, at - (text.rfind("\n", 0, at) + 1))


def document(uri: str) -> types.TextDocumentIdentifier:
    return types.TextDocumentIdentifier(uri)


async def hover_text(client, uri, position) -> str:
    found = await client.text_document_hover_async(types.HoverParams(document(uri), position))
    return found.contents.value if found else ""


# ---- diagnostics ------------------------------------------------------------------------------


@on_server
async def test_errors_are_diagnostics_with_their_range_and_a_change_fixes_them(client, tmp_path):
    path = tmp_path / "broken.spec"
    text = "component Broken {\n    var x [m];\n    der(x) = -k*x;\n}\n"
    path.write_text(text)
    uri = await open_document(client, path)
    found = client.diagnostics[uri]
    assert [d.message for d in found] == ["unknown name `k`"]
    assert found[0].severity == types.DiagnosticSeverity.Error
    assert (found[0].range.start.line, found[0].range.start.character,
            found[0].range.end.character) == (2, 14, 15)
    fixed = await change_document(client, uri, text.replace("var x [m];",
                                                            "var x [m];\n    param k = 2 [1/s];"))
    assert fixed == []
    shown = await hover_text(client, uri, types.Position(3, 8))
    assert "**state**" in shown and "der(x) := -k*x" in shown
    broken = await change_document(client, uri, text.replace("der(x) = -k*x;", "der(x) = ;"))
    assert len(broken) == 1 and broken[0].range.start.line == 2
    close_document(client, uri)


@on_server
async def test_a_missing_package_is_a_diagnostic_at_its_import(client, tmp_path):
    path = tmp_path / "imports.spec"
    path.write_text("import nowhere.parts;\n\ncomponent A {\n    var x;\n    x = 1;\n}\n")
    uri = await open_document(client, path)
    [found] = client.diagnostics[uri]
    assert found.range.start.line == 0 and "cannot import `nowhere.parts`" in found.message
    close_document(client, uri)


@on_server
async def test_notes_are_related_information(client):
    uri = await open_document(client, SERVOVALVE)
    [balance] = client.diagnostics[uri]
    assert balance.severity == types.DiagnosticSeverity.Information
    assert "not balanced: 156 equations for 157 unknowns" in balance.message
    [note] = balance.related_information
    assert "`U` is determined by no equation" in note.message
    assert note.location.range.start == where(SERVOVALVE, "U [V]")


# ---- hover ------------------------------------------------------------------------------------


@on_server
async def test_hover_shows_declaration_role_and_the_step_that_computes_it(client):
    uri = await open_document(client, FIG4)
    text = await hover_text(client, uri, where(FIG4, "sv.U =", offset=3))
    assert "var U [V]" in text and "input voltage" in text
    assert "**algebraic**" in text and "sv.U := " in text
    text = await hover_text(client, uri, where(FIG4, "Uamp", 1))
    assert "param Uamp = 2 [V]" in text and "**parameter**, value `2`" in text
    text = await hover_text(client, uri, where(FIG4, "sv.z", offset=3))
    assert "**algebraic**; computed by `sv.z := sv.sp.z`" in text
    text = await hover_text(client, uri, where(FIG4, "Servovalve sv", offset=2))
    assert "component servovalve.Servovalve" in text and "Two-stage electro-hydraulic" in text
    text = await hover_text(client, uri, where(FIG4, "ramp"))
    assert "ramp(" in text and "a source" in text


@on_server
async def test_hover_on_an_instance_shows_its_type_and_poles(client):
    uri = await open_document(client, SERVOVALVE)
    text = await hover_text(client, uri, where(SERVOVALVE, "NozzleFlapper nf", offset=15))
    assert "NozzleFlapper nf(l1 = l1" in text and "pole `tm` = (th1, Thd)" in text


# ---- definition and references ----------------------------------------------------------------


@on_server
async def test_definition_of_types_members_and_packages(client):
    uri = await open_document(client, FIG4)
    found = await client.text_document_definition_async(types.DefinitionParams(
        document(uri), where(FIG4, "Servovalve sv")))
    assert found.uri == from_fs_path(str(SERVOVALVE))
    assert found.range.start == where(SERVOVALVE, "Servovalve {")
    found = await client.text_document_definition_async(types.DefinitionParams(
        document(uri), where(FIG4, "sv.z", offset=3)))
    assert found.range.start == where(SERVOVALVE, "z [m]")
    found = await client.text_document_definition_async(types.DefinitionParams(
        document(uri), where(FIG4, "servovalve;")))
    assert found.uri == from_fs_path(str(LIBRARY / "servovalve.spec"))


@on_server
async def test_definition_through_dotted_names(client):
    uri = await open_document(client, SERVOVALVE)
    found = await client.text_document_definition_async(types.DefinitionParams(
        document(uri), where(SERVOVALVE, "nf.IE4.p", offset=3)))
    nozzle = LIBRARY / "servovalve" / "nozzle_flapper.spec"
    assert found.uri == from_fs_path(str(nozzle))
    assert found.range.start == where(nozzle, "Tee IE4", offset=4)


@on_server
async def test_references_of_a_parameter(client):
    uri = await open_document(client, FIG4)
    found = await client.text_document_references_async(types.ReferenceParams(
        context=types.ReferenceContext(include_declaration=True), text_document=document(uri),
        position=where(FIG4, "Uamp = 2")))
    assert sorted(f.range.start.line for f in found) == [5, 8, 14]


# ---- symbols ----------------------------------------------------------------------------------


@on_server
async def test_document_symbols_are_the_outline(client):
    uri = await open_document(client, SERVOVALVE)
    [component] = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(document(uri)))
    assert component.name == "Servovalve" and component.kind == types.SymbolKind.Class
    children = {c.name: c for c in component.children}
    assert children["E"].detail == "param [Pa]" and children["U"].detail == "var [V]"
    assert children["nf"].detail == "NozzleFlapper"
    assert component.range.end.line == SERVOVALVE.read_text().count("\n") - 1


@on_server
async def test_workspace_symbols(client, workspace):
    found = await client.workspace_symbol_async(types.WorkspaceSymbolParams("part"))
    assert "Part" in [s.name for s in found]


# ---- completion -------------------------------------------------------------------------------


async def labels(client, uri, position) -> list[str]:
    found = await client.text_document_completion_async(types.CompletionParams(
        document(uri), position))
    return [item.label for item in found.items]


@on_server
async def test_completion_of_members_modifiers_units_and_packages(client, tmp_path):
    path = tmp_path / "typing.spec"
    text = FIG4.read_text()
    path.write_text(text)
    uri = await open_document(client, path, text)
    members = await labels(client, uri, where(FIG4, "sv.U", offset=3))
    assert {"U", "z", "tm", "nf", "p1"} <= set(members) and "Uamp" not in members
    typed = text.replace("    sv.U =", "    Servovalve sv2(\n    sv.U =")
    client.text_document_did_change(types.DidChangeTextDocumentParams(
        types.VersionedTextDocumentIdentifier(2, uri),
        [types.TextDocumentContentChangeWholeDocument(typed)]))
    line = typed.split("\n").index("    Servovalve sv2(")
    assert {"E", "ltu", "p1"} <= set(await labels(client, uri, types.Position(line, 19)))
    unit = await labels(client, uri, where(FIG4, "[V]", offset=1))
    assert "Pa" in unit and "param" not in unit
    anywhere = await labels(client, uri, types.Position(typed.split("\n").index(
        "    simulate {"), 0))
    assert {"param", "der", "sin", "Uamp", "sv", "servovalve.Servovalve"} <= set(anywhere)
    imports = await labels(client, uri, types.Position(0, 7))
    assert {"electrical", "servovalve", "hydraulics"} <= set(imports)
    close_document(client, uri)


# ---- code lens and commands -------------------------------------------------------------------


@on_server
async def test_code_lens_shows_the_balance_and_runs_check(client):
    uri = await open_document(client, FIG4)
    lenses = await client.text_document_code_lens_async(types.CodeLensParams(document(uri)))
    titles = [lens.command.title for lens in lenses]
    assert titles == ["157 equations, 157 unknowns, 5 states", "check", "plan", "run", "plot"]
    check = lenses[1].command
    result = await client.workspace_execute_command_async(types.ExecuteCommandParams(
        check.command, check.arguments))
    assert result["exit"] == 0 and "component `Fig4` checks out" in result["output"]


@on_server
async def test_code_lens_of_a_library_file_counts_each_component(client):
    uri = await open_document(client, ELECTRICAL)
    lenses = await client.text_document_code_lens_async(types.CodeLensParams(document(uri)))
    resistor = next(lens for lens in lenses if lens.range.start == where(
        ELECTRICAL, "Resistor extends") and lens.command.command == "polesynth.check"
        and lens.command.title != "check")
    assert re.fullmatch(r"\d+ equations, \d+ unknowns, 0 states( \(not balanced\))?",
                        resistor.command.title)


# ---- rename and formatting --------------------------------------------------------------------


@on_server
async def test_rename_a_parameter_across_the_workspace(client, workspace):
    parts = workspace / "parts.spec"
    uri = await open_document(client, parts)
    position = where(parts, "k = 1")
    ready = await client.text_document_prepare_rename_async(types.PrepareRenameParams(
        document(uri), position))
    assert ready.start == position
    edit = await client.text_document_rename_async(types.RenameParams(document(uri), position,
                                                                      "gain"))
    lines = {uri: sorted((e.range.start.line, e.range.start.character) for e in edits)
             for uri, edits in edit.changes.items()}
    assert lines == {uri: [(2, 10), (4, 8)],
                     from_fs_path(str(workspace / "main.spec")): [(3, 11), (6, 16)]}
    assert {e.new_text for edits in edit.changes.values() for e in edits} == {"gain"}


@on_server
async def test_formatting_is_the_format_command(client, tmp_path, cli):
    path = tmp_path / "messy.spec"
    path.write_text("component  M{param k=2 [1/s] ;var x;der(x)=-k*x;}\n")
    uri = await open_document(client, path)
    [edit] = await client.text_document_formatting_async(types.DocumentFormattingParams(
        document(uri), types.FormattingOptions(4, True)))
    assert edit.new_text == cli("format", path).out == (
        "component M {\n    param k = 2 [1/s];\n    var x;\n    der(x) = -k*x;\n}\n")
    close_document(client, uri)


# ---- no false positives -----------------------------------------------------------------------

_HEAD = re.compile(r"^(?:(/\S+?):(\d+):(\d+)|polesynth): (error|warning|note): (.*)$")
_SEVERITY = {types.DiagnosticSeverity.Error: "error", types.DiagnosticSeverity.Warning: "warning",
             types.DiagnosticSeverity.Information: "note"}


def _checked(cli, path) -> set[tuple]:
    """(file, line, column, severity, message) of each diagnostic and note `check` prints."""
    result = cli("check", path)
    return {(m[1] or str(path), int(m[2] or 1), int(m[3] or 1), m[4], m[5])
            for m in map(_HEAD.match, result.err.splitlines()) if m}


def _published(client, uri_files: dict) -> set[tuple]:
    out = set()
    for uri, diagnostics in client.diagnostics.items():
        if uri not in uri_files:
            continue
        for d in diagnostics:
            out.add((uri_files[uri], d.range.start.line + 1, d.range.start.character + 1,
                     _SEVERITY[d.severity], d.message.split("\n")[0]))
            for note in d.related_information or ():
                start = note.location.range.start
                out.add((uri_files[note.location.uri], start.line + 1, start.character + 1,
                         "note", note.message))
    return out


def _memoized(read):
    """`read_and_parse` keeping each file's parse, as the server does: 100 checks in a row
    would otherwise parse the standard library 100 times."""
    parses = {}

    def read_once(path):
        key = (str(path), os.stat(path).st_mtime_ns)
        if key not in parses:
            parses[key] = read(path)
        return parses[key]

    return read_once


@on_server
async def test_every_spec_of_the_repository_has_exactly_the_diagnostics_of_check(
        client, cli, monkeypatch):
    files = sorted({*SPECS.rglob("*.spec"), *LIBRARY.rglob("*.spec"),
                    *(ROOT / "tests" / "specs").rglob("*.spec")})
    assert len(files) > 50
    for uri in list(client.diagnostics):
        close_document(client, uri)
    client.checked.clear()
    uris = {}
    for path in files:  # opened at once: the server checks while `check` runs here
        uri = from_fs_path(str(path))
        uris[uri] = str(path)
        client.text_document_did_open(types.DidOpenTextDocumentParams(types.TextDocumentItem(
            uri, "spec", 1, path.read_text())))
    monkeypatch.setattr(parser, "read_and_parse", _memoized(parser.read_and_parse))
    expected = await asyncio.to_thread(lambda: set().union(*(_checked(cli, p) for p in files)))
    while any(client.checked.get(uri) != 1 for uri in uris):
        await client.wait_for_notification(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
    files_of = {**uris, **{from_fs_path(f[0]): f[0] for f in expected}}
    assert _published(client, files_of) == expected
    for uri in uris:
        close_document(client, uri)


# ---- the editor package -----------------------------------------------------------------------

EDITOR = ROOT / "editors" / "vscode"


def test_the_vscode_package_is_valid_and_its_grammar_knows_the_keywords():
    package = json.loads((EDITOR / "package.json").read_text())
    json.loads((EDITOR / "language-configuration.json").read_text())
    grammar = json.loads((EDITOR / package["contributes"]["grammars"][0]["path"]).read_text())
    assert package["contributes"]["languages"][0]["extensions"] == [".spec"]
    assert grammar["scopeName"] == package["contributes"]["grammars"][0]["scopeName"]
    words = set()
    for pattern in _patterns(grammar):
        for alternatives in re.findall(r"\\b\(([A-Za-z|_0-9]+)\)", pattern.get("match", "")):
            words |= set(alternatives.split("|"))
    keywords = set(re.findall(r'^[A-Z]+: "([A-Za-z]+)"$',
                              (ROOT / "compiler" / "front" / "grammar.lark").read_text(), re.M))
    assert len(keywords) > 30 and keywords <= words, keywords - words
    built_in = set(builtins.FUNCTIONS) | set(builtins.SOURCES) | set(builtins.TABLES) \
        | set(builtins.EVENT_FUNCTIONS) | set(builtins.REDUCTIONS)
    assert built_in <= words, built_in - words


def _patterns(grammar):
    stack = list(grammar["patterns"]) + [p for r in grammar["repository"].values()
                                         for p in r["patterns"]]
    return [p for p in stack if "match" in p]
