"""Code lenses and the commands they run: above each component its balance, `N equations, M
unknowns, S states` (compiler/plan/balance.py, as `check` counts), and the commands check,
plan, run and plot, which the server runs as `polesynth` itself does, in a process of its own
(a run must never stall the server), and whose output it shows."""

from __future__ import annotations

import asyncio
import os
import sys
import tempfile

from lsprotocol import types

from ..compiler.diagnostics import SpecError
from .documents import Documents, path_of, position, uri_of
from .names import component_spans, package_of

COMMANDS = ("polesynth.check", "polesynth.plan", "polesynth.run", "polesynth.plot")
RUN_TIMEOUT = 600  # seconds a command may take before it is stopped


def code_lenses(documents: Documents, analysis, path: str) -> list[types.CodeLens]:
    tokens = documents.tokens(path)
    package = package_of(tokens)
    out = []
    for name, start, _ in component_spans(tokens):
        ctype = analysis.program.types.get(f"{package}.{name}" if package else name)
        if ctype is None or start + 1 >= len(tokens):
            continue
        token = tokens[start + 1]
        where = types.Range(position(token.line, token.column),
                            position(token.end_line, token.end_column))
        found = analysis.balance_of(ctype)
        if isinstance(found, SpecError):
            title = "does not check: " + found.diagnostics[0].message
        else:
            title = (f"{found.equations} equations, {found.unknowns} unknowns, "
                     f"{found.states} states" + ("" if found.balanced else " (not balanced)"))
        arguments = [uri_of(path), ctype.name]
        out.append(types.CodeLens(where, types.Command(title, "polesynth.check", arguments=arguments)))
        wanted = ["check", "plan"] + (["run", "plot"] if ctype.simulate is not None else [])
        out += [types.CodeLens(where, types.Command(word, f"polesynth.{word}", arguments=arguments))
                for word in wanted]
    return out


def command_line(word: str, path: str, component: str, folder: str) -> list[str]:
    """The `polesynth` command a lens's command runs."""
    base = [sys.executable, "-m", "polesynth.cli"]
    if word == "plot":
        return base + ["run", path, "--component", component, "--plot",
                       os.path.join(folder, component.replace(".", "_") + ".png")]
    return base + [word, path, "--component", component]


def command_handler(name: str):
    word = name.partition(".")[2]

    async def run(ls, uri: str, component: str):
        path = path_of(uri)
        folder = tempfile.mkdtemp(prefix="polesynth-plot-") if word == "plot" else ""
        argv = command_line(word, path, component, folder)
        for directory in ls.lib:
            argv += ["--lib", directory]
        process = await asyncio.create_subprocess_exec(
            *argv, stdout=asyncio.subprocess.PIPE, stderr=asyncio.subprocess.PIPE,
            cwd=os.path.dirname(path) or None)
        try:
            out, err = await asyncio.wait_for(process.communicate(), RUN_TIMEOUT)
        except asyncio.TimeoutError:
            process.kill()
            out, err = b"", f"stopped after {RUN_TIMEOUT} s".encode()
        output = (out.decode(errors="replace") + err.decode(errors="replace")).strip()
        ok = process.returncode == 0
        ls.window_log_message(types.LogMessageParams(types.MessageType.Log,
                                                     " ".join(argv[2:]) + "\n" + output))
        summary = output.splitlines()[-1] if output else f"polesynth {word}: done"
        ls.window_show_message(types.ShowMessageParams(
            types.MessageType.Info if ok else types.MessageType.Error, summary))
        if ok and word == "plot":
            image = command_line(word, path, component, folder)[-1]
            ls.window_show_document(types.ShowDocumentParams(uri_of(image), external=True))
        return {"command": word, "exit": process.returncode, "output": output}

    return run
