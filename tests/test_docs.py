"""The examples of docs/language.md marked ```spec are working specs: each checks out, and
those with a goal or a simulate block compute or run."""

from __future__ import annotations

import re
import shutil

import pytest

from conftest import ROOT

LANGUAGE = (ROOT / "docs" / "language.md").read_text()
EXAMPLES = re.findall(r"```spec\n(.*?)```", LANGUAGE, re.S)


@pytest.mark.parametrize("k", range(len(EXAMPLES)))
def test_an_example_of_the_reference_works(cli, tmp_path, k):
    for f in (ROOT / "specs" / "examples").iterdir():
        shutil.copy(f, tmp_path / f.name)
    path = tmp_path / "example.spec"
    path.write_text(EXAMPLES[k])
    r = cli("check", path)
    assert r.code == 0, r.err
    if "simulate" in EXAMPLES[k]:
        r = cli("run", path)
        assert r.code == 0, r.err
    elif "goal" in EXAMPLES[k]:
        r = cli("compute", path)
        assert r.code == 0, r.err


def test_there_are_examples():
    assert len(EXAMPLES) >= 3
