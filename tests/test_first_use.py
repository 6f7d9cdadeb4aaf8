"""What a new user meets in the first ten minutes: the install, --version, inspecting a spec
without running its code, the plan as a picture, the titles of plots."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from conftest import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    """polesynth's wheel, built once for the tests below."""
    folder = tmp_path_factory.mktemp("wheel")
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--quiet",
         "-w", str(folder), str(ROOT)],
        capture_output=True, text=True, cwd=folder)
    assert build.returncode == 0, build.stderr
    assert "is absent from the `packages` configuration" not in build.stderr
    (built,) = folder.glob("polesynth-*.whl")
    return built


def test_the_wheel_holds_the_grammar_and_the_templates(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "polesynth/compiler/front/grammar.lark" in names
    assert "polesynth/compiler/emit/model.py.j2" in names
    assert {"polesynth/compiler/fmi/fmi2.c.j2", "polesynth/compiler/fmi/fmi2.h"} <= names
    assert "polesynth/cli/__main__.py" in names
    assert "polesynth/runtime/engine/integrate.py" in names
    library = ROOT / "api" / "library"
    assert {f"polesynth/library/{p.relative_to(library)}" for p in library.rglob("*.spec")} \
        <= names


def test_the_installed_wheel_imports_its_standard_library_from_an_empty_folder(wheel,
                                                                              tmp_path):
    """A fresh environment with the wheel installed (its dependencies borrowed from this one's
    site-packages, whose editable polesynth it does not see): `import electrical; import
    blocks;` from a folder that holds nothing else."""
    env = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env)], check=True)
    python = env / "bin" / "python"
    where = "import sysconfig; print(sysconfig.get_paths()['purelib'])"
    fresh = subprocess.run([python, "-c", where], capture_output=True, text=True, check=True)
    ours = subprocess.run([sys.executable, "-c", where], capture_output=True, text=True,
                          check=True)
    (Path(fresh.stdout.strip()) / "dependencies.pth").write_text(ours.stdout)
    install = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install",
                              "--no-deps", "--no-index", "--quiet", str(wheel)],
                             capture_output=True, text=True)
    assert install.returncode == 0, install.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "rc.spec").write_text("""\
import electrical;
import blocks;
component RC {
    electrical.StepVoltage source(V = 1);
    electrical.Resistor r(R = 1000);
    electrical.Capacitor c(C = 1e-3);
    electrical.Ground g;
    blocks.Gain k(k = 2);
    connect(source.p, r.p);
    connect(r.n, c.p);
    connect(c.n, source.n, g.p);
    k.u = c.v;
    init c.v = 0;
    simulate { stop = 1; record = (k.y); }
}
""")
    environment = {k: v for k, v in os.environ.items() if k != "POLESYNTH_PATH"}
    run = subprocess.run([env / "bin" / "polesynth", "run", "rc.spec"], capture_output=True,
                         text=True, cwd=empty, env=environment)
    assert run.returncode == 0, run.stderr
    assert "k.y = 1.26" in run.stdout
    listing = subprocess.run([env / "bin" / "polesynth", "lib"], capture_output=True,
                             text=True, cwd=empty, env=environment)
    installed = listing.stdout.splitlines()[1]
    assert installed.startswith(str(env)) and installed.endswith(os.path.join("polesynth",
                                                                              "library"))
    assert f"electrical  {os.path.join(installed, 'electrical.spec')}" in listing.stdout


def test_version(cli):
    from polesynth.compiler import __version__

    r = cli("--version")
    assert r.code == 0 and r.out.strip() == f"polesynth {__version__}"


HOSTED = """\
component Doubler {
    var a, b;
    a = time;
    a -> b {evil.twice};
    goal -> b;
}
"""


def test_check_and_plan_never_run_a_host_module(cli, write, tmp_path, monkeypatch):
    path = write("doubler.spec", HOSTED)
    marker = tmp_path / "imported.txt"
    write("evil.py", f"open({str(marker)!r}, 'w').write('ran')\ndef twice(x):\n    return 2*x\n")
    monkeypatch.chdir(tmp_path)
    for command in (["check"], ["plan"], ["plan", "--format", "json"], ["plan", "--explain", "b"],
                    ["plan", "--why-not", "b"]):
        r = cli(command[0], path, *command[1:])
        assert r.code == 0, r.err
        assert not marker.exists(), command
    r = cli("compute", path)
    assert r.code == 0 and marker.exists()


def test_plan_of_a_missing_host_module_says_so_without_importing(cli, write):
    path = write("doubler.spec", HOSTED.replace("evil.twice", "absent.twice"))
    r = cli("plan", path)
    assert r.code == 1
    assert "doubler.spec:4:5: error: host module `absent` not found" in r.err


def test_dot_shows_what_each_step_computes(cli):
    r = cli("plan", ROOT / "specs/examples/resistors.spec", "--goal", "u_in, u_out -> i",
            "--format", "dot")
    assert r.code == 0
    assert 'label="1: r1.u_in := u_in", tooltip="resistors.spec:20"' in r.out
    assert 'label="3: block 1, 4 equations\\ntears: r1.i"' in r.out  # a DOT line break
    assert "\\\\n" not in r.out
    if shutil.which("dot"):
        picture = subprocess.run(["dot", "-Tsvg"], input=r.out, capture_output=True, text=True)
        assert picture.returncode == 0, picture.stderr
        assert "r1.u_in := u_in" in picture.stdout and "tears: r1.i" in picture.stdout
        assert "\\n" not in picture.stdout.replace("\n", "")


def test_a_plot_is_titled_by_the_component_and_its_documentation(write):
    from polesynth import load
    from polesynth.compiler.emit.emit import plot_title

    path = write("decay.spec", """\
        /// Exponential decay. A first-order system let go from 1.
        component Decay {
            var x;
            der(x) = -x;
            init x = 1;
            simulate { stop = 1; }
        }
        """)
    assert load(str(path)).run().title == "Exponential decay. A first-order system let go from 1."
    assert plot_title("Fig. 4: step response. U rises linearly to `Uamp` during `tstep`, then "
                      "stays; a family of") == "Fig. 4: step response."
    assert plot_title("") == ""


@pytest.mark.parametrize("command", ["run", "compute"])
def test_a_component_without_what_the_command_needs_is_told_at_its_place(cli, command):
    r = cli(command, ROOT / "specs/examples/resistors.spec")
    assert r.code == 1
    assert r.err.startswith("specs/examples/resistors.spec:14:11: error: ".replace(
        "specs/examples/", str(ROOT / "specs/examples") + "/"))
    if command == "compute":
        assert 'note: a goal: --goal "u_in, u_out -> i"' in r.err
    else:
        assert "has no `simulate` block" in r.err
