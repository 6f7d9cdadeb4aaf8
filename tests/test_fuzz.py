"""Seeded mutations of the real specs (v1 and v2: the project's specs, the finding specs of
tests/specs, the hostile inputs of tests/hostile), of their file names and of their CSV tables:
no input, however broken, gives a traceback, a hang or a memory bomb. Each check runs under a
time and a memory limit, so that a regression fails its test instead of stopping the suite."""

from __future__ import annotations

import random
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import SPECS, limited

TESTS = Path(__file__).parent
SOURCES = sorted(SPECS.rglob("*.spec"))
FILES = sorted(p for p in SPECS.rglob("*") if p.suffix in (".spec", ".csv"))
MORE = sorted((TESTS / "specs").rglob("*.spec")) + sorted((TESTS / "hostile").glob("*.spec"))
def answers(cli, command: str, path) -> object:
    """The command's result, which must be a clear answer: exit 0 or 1, never a traceback."""
    with limited():
        r = cli(command, path)
    assert r.code in (0, 1), (command, path.read_text(errors="replace"), r.err)
    assert "internal error" not in r.err and "Traceback" not in r.err, r.err
    if r.code == 1:
        assert "error:" in r.err
    return r
ODD = ["@", "#", "$", "\\", "'", "`", "\x00", "\x7f", "é", "∂", "\ufeff", "/*", "*/", "//", '"',
       "{", "}", "(", ")", "[", "]", ";", ",", ".", "->", "=", "==", "^", "-", "1e999", "der",
       "time", "if", "then", "else", "0", ".5e", "\t", "\n", "pole", "extends", "import",
       "for", "in", ":", "1:3", "[2]", " [", "sum(", "connect(", "flow ", "package p;", "when",
       "[1, 2]", '"x.csv"', "interp(", "table(", "0:0", ":=", "reinit(", "discrete ",
       "when time > 1 {", "sample(", "noEvent(", "initial {", "state "]


def mutate(text: str, rng: random.Random) -> str:
    for _ in range(rng.randint(1, 4)):
        kind = rng.randrange(6)
        i = rng.randrange(len(text) + 1)
        if kind == 0:  # delete a span
            text = text[:i] + text[i + rng.randint(1, 12):]
        elif kind == 1:  # insert something odd
            text = text[:i] + rng.choice(ODD) + text[i:]
        elif kind == 2:  # duplicate a span
            j = min(len(text), i + rng.randint(1, 40))
            text = text[:j] + text[i:j] + text[j:]
        elif kind == 3:  # swap two lines
            lines = text.split("\n")
            a, b = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[a], lines[b] = lines[b], lines[a]
            text = "\n".join(lines)
        elif kind == 4:  # truncate
            text = text[:i]
        else:  # replace a name by a near miss
            text = text[:i] + rng.choice("abxyzqR_") + text[i + 1:]
    return text


@pytest.mark.parametrize("seed", range(4))
def test_mutated_specs_never_crash(cli, tmp_path, seed):
    rng = random.Random(seed)
    for source in SOURCES:
        text = source.read_text()
        # keep the imports resolvable: mutate a copy beside copies of the library
        for dep in FILES:
            target = tmp_path / dep.relative_to(SPECS)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(dep.read_text())
        path = tmp_path / source.relative_to(SPECS)
        for _ in range(4):
            path.write_text(mutate(text, rng))
            began = time.perf_counter()
            for command in ("check", "plan"):
                if answers(cli, command, path).code == 1:
                    break
            assert time.perf_counter() - began < 20


@pytest.mark.parametrize("seed", range(2))
def test_mutated_hybrid_and_hostile_specs_never_crash(cli, tmp_path, seed):
    rng = random.Random(100 + seed)
    for source in MORE:
        folder = tmp_path / source.parent.name
        folder.mkdir(exist_ok=True)
        for csv in source.parent.glob("*.csv"):
            (folder / csv.name).write_text(csv.read_text())
        path = folder / source.name
        text = source.read_text(encoding="utf-8", errors="replace")
        for _ in range(2):
            path.write_text(mutate(text, rng), encoding="utf-8")
            answers(cli, "check", path)


NAME_ODD = ['"', "'", '"""', "\\", "*/", "/*", "$(", "`", "{", "}", " ", "%", "é", "\u202e",
            "\r", "\n", "\t", "\x1b", ";", "#"]


def test_hostile_file_names_never_crash(cli, tmp_path):
    rng = random.Random(7)
    decay = (SPECS / "examples" / "decay.spec").read_text()
    for k in range(24):
        name = "".join(rng.choice(NAME_ODD + ["a", "b"]) for _ in range(rng.randint(1, 6)))
        name = name.replace("/", "")  # a name, not a path
        folder = tmp_path / f"case{k}"
        folder.mkdir()
        path = folder / f"{name}.spec"
        path.write_text(decay)
        for command in ("check", "run"):
            answers(cli, command, path)


def test_mutated_tables_never_crash(cli, tmp_path):
    rng = random.Random(3)
    spec = tmp_path / "sources.spec"
    spec.write_text((SPECS / "examples" / "sources.spec").read_text())
    table = (SPECS / "examples" / "profile.csv").read_text()
    for _ in range(30):
        (tmp_path / "profile.csv").write_text(mutate(table, rng))
        answers(cli, "check", spec)


def test_random_bytes_never_crash(cli, tmp_path):
    rng = random.Random(1)
    path = tmp_path / "noise.spec"
    for _ in range(40):
        path.write_bytes(bytes(rng.randrange(256) for _ in range(rng.randint(0, 300))))
        r = cli("check", path)
        assert r.code in (0, 1) and "internal error" not in r.err


def test_the_installed_command_prints_no_traceback(tmp_path):
    path = tmp_path / "bad.spec"
    path.write_text("component A {\n  var x;\n  x = = 1;\n}\n")
    done = subprocess.run([sys.executable, "-m", "polesynth.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith(f"{path}:3:7: error: unexpected `=`")
