"""Hostile names: a spec's file name or folder that holds code or comment ends reaches the
generated Python and C only as escaped text, and nothing of it runs."""

from __future__ import annotations

import zipfile

from conftest import SPECS

DECAY = (SPECS / "examples" / "decay.spec").read_text()


def test_a_file_name_that_ends_the_docstring_runs_nothing(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / 'a"""+str(open("PWNED","w").write("x"))+"""b.spec'
    path.write_text(DECAY)
    out = tmp_path / "model.py"
    assert cli("compile", path, "-o", out).code == 0
    assert cli("run", path).code == 0
    assert not (tmp_path / "PWNED").exists()
    compile(out.read_text(), str(out), "exec")  # still Python, the name inside its docstring


def test_a_line_break_in_a_file_name_stays_inside_its_comment(cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    part = tmp_path / 'part\r    import os; os.system("touch PWNED")\r    #.spec'
    part.write_text("component Part { param k = 1; var x; der(x) = -k*x; init x = 1; }\n")
    main = tmp_path / "main.spec"
    main.write_text('import "' + part.name + '";\n'
                    + "component Main { Part p; simulate { stop = 1; } }\n")
    r = cli("run", main)
    assert "internal error" not in r.err
    assert not (tmp_path / "PWNED").exists(), r.err


def test_a_folder_that_closes_a_c_comment_does_not_reach_the_fmu_as_code(cli, tmp_path):
    folder = tmp_path / "x*" / "int pwned = 1;"
    folder.mkdir(parents=True)
    path = folder / "decay.spec"
    path.write_text(DECAY)
    fmu = tmp_path / "decay.fmu"
    cli("export", path, "--fmi", "2.0", "-o", fmu)
    source = zipfile.ZipFile(fmu).read("sources/fmi2.c").decode()
    head, rest = source.split("*/", 1)
    assert "int pwned = 1;" in head and "int pwned" not in rest
