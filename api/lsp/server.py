"""`polesynth lsp`: the language server over stdio, on pygls. This module wires the protocol's
requests to the modules that answer them and keeps the checking off the request loop.

The first check after the start publishes the front end's findings (syntax, names, packages,
units) before the rest of the compiler has loaded, then the whole check's. Checking runs in one
worker thread (the compiler's parser is not reentrant), a short while after
the last change (debounced); a result for a text that has changed since is dropped, and a
change that arrives while a check runs waits for it in the worker, never on the loop: hover,
completion and the rest answer from the last analysis at once.
"""

from __future__ import annotations

import asyncio
import logging
from concurrent.futures import ThreadPoolExecutor

from lsprotocol import types
from pygls.lsp.server import LanguageServer

from ..compiler import __version__
from ..compiler.diagnostics import SpecError, render
from ..compiler.front.format import format_text
from . import completion, hover, lenses, navigation
from .diagnostics import Analysis, Published, analyse, internal_error, to_protocol
from .documents import Documents, path_of, workspace_specs
from .names import target_at

DEBOUNCE = 0.05  # seconds after the last change before a check starts
IDLE = 1.0  # seconds without a change before the workspace's files are indexed


class PolesynthServer(LanguageServer):
    def __init__(self, lib=()):
        super().__init__("polesynth", __version__)
        self.lib = tuple(lib)
        self.documents = Documents()
        self.analyses: dict[str, Analysis] = {}  # the latest analysis of each open document
        self.resolved: dict[str, Analysis] = {}  # the latest whose program resolved
        self.published = Published()
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="polesynth-check")
        self.pending: dict[str, asyncio.Task] = {}
        self.workspace_programs: dict = {}  # file -> (program, stamps of its files)
        self.indexing: asyncio.Task | None = None  # the workspace's files, resolved once
        self.last_change = 0.0  # loop time of the last change or open
        self.warm = False  # the first check has begun: the compiler's passes are loading

    # ---- checking -------------------------------------------------------------------------

    async def in_worker(self, function, *args):
        return await asyncio.get_running_loop().run_in_executor(self.worker, function, *args)

    def schedule(self, path: str, delay: float = DEBOUNCE) -> None:
        self.last_change = asyncio.get_running_loop().time()
        task = self.pending.get(path)
        if task is not None:
            task.cancel()
        self.pending[path] = asyncio.ensure_future(self.check_later(path, delay))

    async def check_later(self, path: str, delay: float) -> None:
        await asyncio.sleep(delay)
        version = self.documents.versions.get(path)
        if not self.warm:  # the front end's findings while the rest of the compiler loads
            self.warm = True
            front = await self.in_worker(self.analyse_now, path, version, True)
            if front is None or self.documents.versions.get(path) != version:
                return
            self.store(path, front, version)
            if front.complete:
                return
        analysis = await self.in_worker(self.analyse_now, path, version, False)
        if analysis is None or self.documents.versions.get(path) != version:
            return  # stale: a newer check of a newer text follows
        self.store(path, analysis, version)
        if self.indexing is None:
            self.indexing = asyncio.ensure_future(self.index_workspace())

    async def index_workspace(self) -> None:
        """Resolve the workspace's files for references and rename ahead of the first request,
        while the documents rest, one file a job: a check waits behind one file at most."""
        loop = asyncio.get_running_loop()
        for file in self.workspace_files():
            while loop.time() - self.last_change < IDLE or any(
                    not task.done() for task in self.pending.values()):
                await asyncio.sleep(IDLE / 4)
            if not any(file in a.files.files for a in self.resolved.values()):
                await self.in_worker(self.index_now, file)

    def index_now(self, file: str) -> None:
        try:
            navigation.index(self, file)
        except Exception:  # a bug of the compiler met in a file nobody asked about yet
            logging.exception("indexing %s", file)

    def analyse_now(self, path: str, version, front_only: bool) -> Analysis | None:
        """In the worker: the analysis of the document as it is now; None where it changed
        since the check was scheduled."""
        if self.documents.versions.get(path) != version:
            return None
        text = self.documents.texts.get(path)
        try:
            return analyse(path, text, self.lib, self.documents.read, front_only)
        except Exception as exc:  # a bug of the compiler must not take the server down
            logging.exception("checking %s", path)
            return internal_error(path, text, exc)

    def store(self, path: str, analysis: Analysis, version: int | None) -> None:
        self.analyses[path] = analysis
        if analysis.program is not None:
            self.resolved[path] = analysis
        # the document's own diagnostics come last, with the version checked: a client that
        # sees them has all of the check's
        *others, own = self.published.update(path, to_protocol(analysis.diagnostics, path))
        for uri, diagnostics in others:
            self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
                uri, diagnostics))
        self.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
            own[0], own[1], version=version if analysis.complete else None))

    def dependents(self, path: str) -> list[str]:
        """The other open documents whose last analysis read `path`."""
        return [p for p, a in self.analyses.items()
                if p != path and a.files is not None and path in a.files.files]

    def latest(self, path: str) -> Analysis | None:
        """The analysis to answer a request from: the latest whose program resolved."""
        return self.resolved.get(path)

    def folders(self) -> list[str]:
        workspace = self.workspace
        folders = [path_of(f.uri) for f in workspace.folders.values()] if workspace else []
        if not folders and workspace is not None and workspace.root_path:
            folders = [workspace.root_path]
        return folders

    def workspace_files(self) -> list[str]:
        return sorted(set(workspace_specs(self.folders())) | set(self.documents.texts))


def serve(lib=()) -> None:
    server = build(lib)
    server.start_io()


def build(lib=()) -> PolesynthServer:
    server = PolesynthServer(lib)

    @server.feature(types.TEXT_DOCUMENT_DID_OPEN)
    def did_open(ls: PolesynthServer, params: types.DidOpenTextDocumentParams):
        path = path_of(params.text_document.uri)
        ls.documents.open(path, params.text_document.text, params.text_document.version)
        ls.schedule(path, 0)

    @server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
    def did_change(ls: PolesynthServer, params: types.DidChangeTextDocumentParams):
        uri = params.text_document.uri
        path = path_of(uri)
        document = ls.workspace.get_text_document(uri)
        ls.documents.open(path, document.source, params.text_document.version)
        ls.schedule(path)
        for other in ls.dependents(path):
            ls.schedule(other)

    @server.feature(types.TEXT_DOCUMENT_DID_SAVE)
    def did_save(ls: PolesynthServer, params: types.DidSaveTextDocumentParams):
        for path in list(ls.documents.texts):
            ls.schedule(path)

    @server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
    def did_close(ls: PolesynthServer, params: types.DidCloseTextDocumentParams):
        path = path_of(params.text_document.uri)
        ls.documents.close(path)
        task = ls.pending.pop(path, None)
        if task is not None:
            task.cancel()
        ls.analyses.pop(path, None)
        ls.resolved.pop(path, None)
        for uri, diagnostics in ls.published.forget(path):
            ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(
                uri, diagnostics))

    @server.feature(types.TEXT_DOCUMENT_FORMATTING)
    async def formatting(ls: PolesynthServer, params: types.DocumentFormattingParams):
        path = path_of(params.text_document.uri)
        text = ls.documents.text(path)
        if text is None:
            return None
        try:
            formatted = await ls.in_worker(format_text, text, path)
        except SpecError as exc:  # refused whole: never half-formatted
            ls.window_show_message(types.ShowMessageParams(
                types.MessageType.Warning, "polesynth: not formatted: "
                + render(exc.diagnostics[0])))
            return None
        if formatted == text:
            return []
        lines = text.split("\n")
        end = types.Position(len(lines) - 1, len(lines[-1]))
        return [types.TextEdit(types.Range(types.Position(0, 0), end), formatted)]

    @server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
    def document_symbols(ls: PolesynthServer, params: types.DocumentSymbolParams):
        return navigation.document_symbols(ls.documents, path_of(params.text_document.uri))

    @server.feature(types.WORKSPACE_SYMBOL)
    async def workspace_symbols(ls: PolesynthServer, params: types.WorkspaceSymbolParams):
        return await ls.in_worker(navigation.workspace_symbols, ls.documents,
                                  ls.workspace_files(), params.query)

    @server.feature(types.TEXT_DOCUMENT_HOVER)
    async def on_hover(ls: PolesynthServer, params: types.HoverParams):
        path = path_of(params.text_document.uri)
        analysis = ls.latest(path)
        place = navigation.place_at(ls.documents, analysis, path, params.position)
        if place is None:
            return None
        target = target_at(place)
        if target is None:
            return None
        dynamics = None
        if target.is_member and analysis.root is not None and target.parts:
            dynamics = await ls.in_worker(analysis.dynamics)
        return hover.hover(target, analysis, dynamics, place)

    @server.feature(types.TEXT_DOCUMENT_DEFINITION)
    def definition(ls: PolesynthServer, params: types.DefinitionParams):
        path = path_of(params.text_document.uri)
        return navigation.definition(ls.documents, ls.latest(path), path, params.position)

    @server.feature(types.TEXT_DOCUMENT_REFERENCES)
    async def references(ls: PolesynthServer, params: types.ReferenceParams):
        path = path_of(params.text_document.uri)
        return await ls.in_worker(navigation.references, ls, path, params.position,
                                  params.context.include_declaration)

    @server.feature(types.TEXT_DOCUMENT_PREPARE_RENAME)
    def prepare_rename(ls: PolesynthServer, params: types.PrepareRenameParams):
        path = path_of(params.text_document.uri)
        return navigation.prepare_rename(ls.documents, ls.latest(path), path, params.position)

    @server.feature(types.TEXT_DOCUMENT_RENAME)
    async def rename(ls: PolesynthServer, params: types.RenameParams):
        path = path_of(params.text_document.uri)
        return await ls.in_worker(navigation.rename, ls, path, params.position,
                                  params.new_name)

    @server.feature(types.TEXT_DOCUMENT_COMPLETION,
                    types.CompletionOptions(trigger_characters=[".", "(", "[", ","]))
    def on_completion(ls: PolesynthServer, params: types.CompletionParams):
        path = path_of(params.text_document.uri)
        return completion.complete(ls.documents, ls.latest(path), path, params.position)

    @server.feature(types.TEXT_DOCUMENT_CODE_LENS)
    async def code_lens(ls: PolesynthServer, params: types.CodeLensParams):
        path = path_of(params.text_document.uri)
        analysis = ls.latest(path)
        if analysis is None:
            return []
        return await ls.in_worker(lenses.code_lenses, ls.documents, analysis, path)

    for name in lenses.COMMANDS:
        server.command(name)(lenses.command_handler(name))

    return server
