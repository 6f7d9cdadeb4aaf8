"""The language server's latencies, measured with the client the tests use (pytest-lsp over
stdio): start to first diagnostics; diagnostics after a one-character change (95th percentile)
on the servovalve and on a 10,000-equation spec written with `for`; hover and completion.

    python benchmarks/bench_lsp.py [repeats]
"""

from __future__ import annotations

import asyncio
import statistics
import sys
import tempfile
import time
from pathlib import Path

from lsprotocol import types
from pygls.protocol import default_converter
from pygls.uris import from_fs_path
from pytest_lsp import LanguageClient, client_capabilities
from pytest_lsp.client import DEFAULT_CLIENT_FEATURES, register_lsp_features

from chain_spec import array_chain_spec
from common import POLESYNTH, ROOT, fresh_cache, table

SERVOVALVE = ROOT / "api" / "library" / "servovalve" / "servovalve.spec"
FIG4 = ROOT / "specs" / "servovalve" / "fig4_step.spec"


def _record(client: LanguageClient, params: types.PublishDiagnosticsParams):
    client.diagnostics[params.uri] = params.diagnostics
    client.first.setdefault(params.uri, time.perf_counter())
    if params.version is not None:
        client.checked[params.uri] = params.version
        client.arrived.set()


CACHE = fresh_cache()  # one private cache: after the first start the parser reads its tables


async def started(env=None) -> tuple[LanguageClient, float]:
    client = LanguageClient(converter_factory=default_converter)
    client.checked, client.arrived, client.first = {}, asyncio.Event(), {}
    register_lsp_features(client, {**DEFAULT_CLIENT_FEATURES,
                                   types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS: _record})
    began = time.perf_counter()
    await client.start_io(*POLESYNTH, "lsp", env=env or CACHE)
    await client.initialize_session(types.InitializeParams(
        capabilities=client_capabilities("visual-studio-code"), root_uri=from_fs_path(str(ROOT))))
    return client, began


async def checked(client: LanguageClient, uri: str, version: int) -> None:
    while client.checked.get(uri) != version:
        client.arrived.clear()
        await client.arrived.wait()


async def open_document(client: LanguageClient, path: Path) -> str:
    uri = from_fs_path(str(path))
    client.text_document_did_open(types.DidOpenTextDocumentParams(types.TextDocumentItem(
        uri, "spec", 1, path.read_text())))
    await checked(client, uri, 1)
    return uri


async def first_diagnostics(env=None) -> tuple[float, float]:
    """Seconds from the server's start to its first diagnostics of a document opened at once
    (the front end's), and to the whole check's."""
    client, began = await started(env)
    uri = await open_document(client, FIG4)
    seconds = time.perf_counter() - began, client.first[uri] - began
    await stop(client)
    return seconds


async def stop(client: LanguageClient) -> None:
    await client.shutdown_session()
    await client.stop()


async def after_changes(client: LanguageClient, path: Path, needle: str, repeats: int):
    """Seconds from a one-character change (`needle`'s last character, replaced by another and
    back) to the diagnostics of the changed text."""
    uri = await open_document(client, path)
    text = path.read_text()
    at = text.index(needle) + len(needle) - 1
    other = text[:at] + ("3" if text[at] != "3" else "4") + text[at + 1:]
    seconds = []
    for version in range(2, repeats + 2):
        began = time.perf_counter()
        client.text_document_did_change(types.DidChangeTextDocumentParams(
            types.VersionedTextDocumentIdentifier(version, uri),
            [types.TextDocumentContentChangePartial(
                types.Range(_position(text, at), _position(text, at + 1)),
                (other if version % 2 == 0 else text)[at])]))
        await checked(client, uri, version)
        seconds.append(time.perf_counter() - began)
    return seconds


def _position(text: str, offset: int) -> types.Position:
    line = text.count("\n", 0, offset)
    return types.Position(line, offset - (text.rfind("\n", 0, offset) + 1))


async def requests(client: LanguageClient, path: Path, needle: str, repeats: int, ask):
    uri = from_fs_path(str(path))
    text = path.read_text()
    where = _position(text, text.index(needle) + len(needle))
    seconds = []
    for _ in range(repeats):
        began = time.perf_counter()
        await ask(client, uri, where)
        seconds.append(time.perf_counter() - began)
    return seconds


async def hover(client, uri, where):
    return await client.text_document_hover_async(types.HoverParams(
        types.TextDocumentIdentifier(uri), where))


async def completion(client, uri, where):
    return await client.text_document_completion_async(types.CompletionParams(
        types.TextDocumentIdentifier(uri), where))


def p95(seconds: list[float]) -> float:
    return statistics.quantiles(seconds, n=20)[-1] if len(seconds) > 1 else seconds[0]


def ms(seconds: float) -> str:
    return f"{seconds * 1e3:.0f} ms"


async def main(repeats: int) -> None:
    cold = await first_diagnostics(fresh_cache())
    starts = [await first_diagnostics() for _ in range(5)]
    client, _ = await started()
    chain = Path(tempfile.mkdtemp(prefix="polesynth-lsp-")) / "chain10000.spec"
    chain.write_text(array_chain_spec(10_000))
    servovalve = await after_changes(client, SERVOVALVE, "param E = 2", repeats)
    fig4 = await after_changes(client, FIG4, "param Uamp = 2", repeats)
    big = await after_changes(client, chain, "param tau = 1", max(10, repeats // 4))
    await open_document(client, FIG4)
    hovers = await requests(client, FIG4, "sv.U", repeats * 2, hover)
    completions = await requests(client, FIG4, "sv.", repeats * 2, completion)
    await stop(client)
    rows = [
        ("start to first diagnostics (fig4_step.spec: the front end's), median of 5",
         ms(statistics.median(s[1] for s in starts)), "1 s"),
        ("start to the whole check's diagnostics (fig4_step.spec), median of 5",
         ms(statistics.median(s[0] for s in starts)), ""),
        ("the same, first start of all (the parser's tables built, not read from the cache)",
         f"{ms(cold[1])}, {ms(cold[0])}", ""),
        ("diagnostics after a 1-character change, p95: servovalve.spec (library)",
         ms(p95(servovalve)), "250 ms"),
        ("diagnostics after a 1-character change, p95: fig4_step.spec (servovalve driven)",
         ms(p95(fig4)), "250 ms"),
        ("diagnostics after a 1-character change, p95: 10,000 equations with `for`",
         ms(p95(big)), "2 s"),
        ("hover, p95 (fig4_step.spec, `sv.U`)", ms(p95(hovers)), "100 ms"),
        ("completion after `sv.`, p95", ms(p95(completions)), "100 ms"),
    ]
    print(table(rows, ("what", "figure", "target")))


if __name__ == "__main__":
    asyncio.run(main(int(sys.argv[1]) if len(sys.argv) > 1 else 40))
