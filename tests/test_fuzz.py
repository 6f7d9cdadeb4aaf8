"""Seeded mutations of the real specs: no input, however broken, gives a traceback or a hang."""

from __future__ import annotations

import random
import subprocess
import sys
import time

import pytest

from conftest import SPECS

SOURCES = sorted(SPECS.rglob("*.spec"))
FILES = sorted(p for p in SPECS.rglob("*") if p.suffix in (".spec", ".csv"))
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


@pytest.mark.parametrize("seed", range(8))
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
                r = cli(command, path)
                assert r.code in (0, 1), (command, path.read_text(), r.err)
                assert "internal error" not in r.err and "Traceback" not in r.err, r.err
                if r.code == 1:
                    assert "error:" in r.err
                    break
            assert time.perf_counter() - began < 20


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
    done = subprocess.run([sys.executable, "-m", "polesynth.compiler.cli", "check", str(path)],
                          capture_output=True, text=True)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert done.stderr.startswith(f"{path}:3:7: error: unexpected `=`")
