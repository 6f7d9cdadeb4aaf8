"""A user's controls of a run (language v3, Run-time settings; issue 29): the plot's panels,
its time axis, its numbers."""

from __future__ import annotations

import pytest

from polesynth import load

FLAT = """
/// A slow drift around a large value, over two days
component Drift {
    var x, y;
    init x = 1.2913627;
    der(x) = 1e-14;
    y = 2*x;
    simulate { stop = 172800; output = 3600; record = (x, y); }
}
"""

FAST = """
component Fast {
    var x;
    init x = 1;
    der(x) = -100*x;
    simulate { stop = 0.05; output = 0.001; }
}
"""


def test_the_time_axis_takes_the_unit_of_the_run_and_a_flat_curve_reads_as_its_value(write):
    fig = load(write("drift.spec", FLAT)).run().plot()
    assert fig.axes[-1].get_xlabel() == "time [h]"
    assert fig.axes[-1].get_xlim()[1] == pytest.approx(48, rel=0.1)
    fig.canvas.draw()
    assert fig.axes[0].yaxis.get_major_formatter().get_offset() == ""
    fast = load(write("fast.spec", FAST)).run().plot()
    assert fast.axes[-1].get_xlabel() == "time [ms]"


def test_plot_vars_chooses_the_panels_in_its_order(cli, write, tmp_path):
    path = write("drift.spec", FLAT)
    fig = load(path).run().plot(variables=["y"])
    assert [ax.get_ylabel() for ax in fig.axes] == ["y"]
    r = cli("run", path, "--plot", tmp_path / "p.png", "--plot-vars", "y,x")
    assert r.code == 0, r.err
    assert (tmp_path / "p.png").stat().st_size > 0


def test_plot_vars_names_a_recorded_variable(cli, write, tmp_path):
    path = write("drift.spec", FLAT)
    r = cli("run", path, "--plot", tmp_path / "p.png", "--plot-vars", "x,yy")
    assert r.code == 1
    assert "--plot-vars yy: `yy` is not recorded by this run; did you mean `y`?" in r.err
    r = cli("run", path, "--plot-vars", "x")
    assert r.code == 1 and "give --plot FILE too" in r.err
    with pytest.raises(KeyError, match="did you mean `y`"):
        load(path).run().plot(variables=["yy"])


def test_the_files_a_run_writes_follow_the_umask(cli, write, tmp_path):
    import os

    path = write("fast.spec", FAST.replace("simulate { ", "simulate { sweep x0 = [1, 2]; ")
                 .replace("init x = 1;", "init x = x0;").replace("var x;", "param x0 = 1;\n"
                                                                   "    var x;"))
    old = os.umask(0o027)
    try:
        assert cli("run", path, "--out", tmp_path / "r.csv").code == 0
        assert cli("run", path, "--out", tmp_path / "study/").code == 0
    finally:
        os.umask(old)
    assert (tmp_path / "r.csv").stat().st_mode & 0o777 == 0o640
    files = [p for p in (tmp_path / "study").iterdir() if p.is_file()]
    assert files and all(p.stat().st_mode & 0o777 == 0o640 for p in files)


def test_a_plot_title_is_never_cut_mid_sentence(write):
    from polesynth.compiler.emit.emit import plot_title

    doc = ("A DC drive with speed and current control: a PI speed controller; the\n"
           "current controller limits the armature current. Tuned by symmetric optimum.")
    assert plot_title(doc) == ("A DC drive with speed and current control: a PI speed "
                               "controller; the current controller limits the armature current.")
    # an abbreviation's full stop ends no sentence
    assert plot_title("Fig. 5: step response at U = 8 V, a family of curves over the supply "
                      "pressure.") == ("Fig. 5: step response at U = 8 V, a family of curves "
                                       "over the supply pressure.")
    path = write("drive.spec", "/// " + doc.replace("\n", "\n/// ") + "\n" + FAST.lstrip())
    fig = load(path).run().plot()
    title = fig._suptitle.get_text().replace("\n", " ")
    assert title.endswith("limits the armature current.")


@pytest.mark.parametrize("name", ["run.CSV", "run.Npz"])
def test_out_takes_the_extension_in_any_case(cli, write, tmp_path, name):
    import numpy as np

    path = write("fast.spec", FAST)
    r = cli("run", path, "--out", tmp_path / name)
    assert r.code == 0, r.err
    assert (tmp_path / name).is_file()
    if name.lower().endswith(".npz"):
        assert "x" in np.load(tmp_path / name).files
    else:
        assert (tmp_path / name).read_text().startswith("time,x")


@pytest.mark.parametrize("name", ["run.txt", "/dev/null"])
def test_out_that_is_neither_a_file_type_nor_a_folder_is_an_error(cli, write, name):
    r = cli("run", write("fast.spec", FAST), "--out", name)
    assert r.code == 1
    assert f"--out {name}: " in r.err and "internal error" not in r.err


NO_BLOCK = """
component Lag {
    param T = 0.5;
    var x, y;
    init x = 1;
    der(x) = -x/T;
    y = 2*x;
}
"""


def test_settings_flags_override_the_simulate_block(cli, write, tmp_path):
    import math

    path = write("fast.spec", FAST)
    out = tmp_path / "r.csv"
    r = cli("run", path, "--stop", "0.02", "--output", "0.005", "--rtol", "1e-10", "--atol",
            "1e-12", "--method", "bdf", "--out", out)
    assert r.code == 0, r.err
    assert "t = 0 .. 0.02 s, bdf" in r.out
    rows = out.read_text().splitlines()[1:]
    assert [float(row.split(",")[0]) for row in rows] == pytest.approx([0, 0.005, 0.01, 0.015,
                                                                       0.02])
    assert float(rows[-1].split(",")[1]) == pytest.approx(math.exp(-2), rel=1e-7)


def test_a_run_without_a_simulate_block_takes_its_stop_from_the_flag(cli, write, tmp_path):
    import math

    path = write("lag.spec", NO_BLOCK)
    r = cli("run", path)
    assert r.code == 1 and "has no `simulate` block" in r.err
    r = cli("run", path, "--stop", "1", "--record", "x,y", "--out", tmp_path / "r.csv")
    assert r.code == 0, r.err
    header, *rows = (tmp_path / "r.csv").read_text().splitlines()
    assert header == "time,x,y"
    assert float(rows[-1].split(",")[1]) == pytest.approx(math.exp(-2), rel=1e-5)


@pytest.mark.parametrize("flags, says", [
    (["--rtol", "-1"], "--rtol -1: `rtol` and `atol` must be positive"),
    (["--stop", "-1"], "--stop -1: `stop` (-1) must be after `start` (0)"),
    (["--method", "rk9"], "--method rk9: the method is one of"),
    (["--record", "xx"], "--record xx: no variable named `xx` in `Fast`; did you mean `x`?"),
    (["--maxevents", "0"], "--maxevents 0: at least 1"),
])
def test_a_setting_the_run_rejects_is_an_error_that_names_the_flag(cli, write, flags, says):
    r = cli("run", write("fast.spec", FAST), *flags)
    assert r.code == 1 and says in r.err, r.err


def test_a_setting_of_the_wrong_type_does_not_parse(write):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "polesynth.cli", "run", str(write("f.spec", FAST)),
                        "--stop", "abc"], capture_output=True, text=True)
    assert r.returncode == 2 and "--stop: invalid float value: 'abc'" in r.stderr


def test_the_api_takes_the_settings_as_keywords(write):
    import math

    model = load(write("lag.spec", NO_BLOCK))
    results = model.run(stop=1, rtol=1e-10, atol=1e-12, record=["y"], T=0.25)
    assert list(results.series) == ["y"] and results.times[-1] == 1
    assert results["y"][-1, 0] == pytest.approx(2 * math.exp(-4), rel=1e-7)
    with pytest.raises(Exception, match=r"run\(rtol=-1\): `rtol` and `atol` must be positive"):
        model.run(stop=1, rtol=-1)


SPOOL = """
component Spool {
    param zmax = 6.8e-4 [m];
    param p0 = 2.1e7 [Pa];
    var z [m], p [Pa], T [K];
    init z = 0;
    der(z) = (zmax - z)/0.01;
    p = p0*z/zmax;
    T = 293.15 + 10*z/zmax;
    simulate { stop = 0.1; output = 0.01; record = (z, p, T); }
}
"""


def test_display_units_in_the_summary_the_plot_and_on_request_the_csv(cli, write, tmp_path):
    import numpy as np

    path = write("spool.spec", SPOOL)
    out = tmp_path / "r.csv"
    r = cli("run", path, "--display", "z=mm", "--display", "p=bar", "--display", "T=degC",
            "--out", out, "--display-csv")
    assert r.code == 0, r.err
    results = load(path).run()
    z, p, T = (results[n][-1, 0] for n in ("z", "p", "T"))
    assert f"  z = {z * 1e3:.6g} [mm]" in r.out
    assert f"  p = {p / 1e5:.6g} [bar]" in r.out
    assert f"  T = {T - 273.15:.6g} [degC]" in r.out
    header, *rows = out.read_text().splitlines()
    assert header == "time,z [mm],p [bar],T [degC]"
    assert float(rows[-1].split(",")[1]) == pytest.approx(z * 1e3, rel=1e-9)
    plain = tmp_path / "plain.csv"
    assert cli("run", path, "--display", "z=mm", "--out", plain).code == 0
    assert plain.read_text().splitlines()[0] == "time,z,p,T"  # SI without --display-csv
    npz = tmp_path / "r.npz"
    assert cli("run", path, "--display", "z=mm", "--out", npz).code == 0
    assert np.load(npz)["z"][-1, 0] == pytest.approx(z)  # NPZ is SI always
    fig = load(path).run(display={"z": "mm"}).plot()
    assert fig.axes[0].get_ylabel() == "z [mm]"
    assert max(fig.axes[0].lines[0].get_ydata()) == pytest.approx(z * 1e3, rel=1e-9)


@pytest.mark.parametrize("flag, says", [
    ("z=bar", "--display z=bar: `z` is in m, and bar measures Pa"),
    ("z=inch", "--display z=inch: `inch` is not a display unit"),
    ("zz=mm", "--display zz=mm: `zz` is not recorded by this run; did you mean `z`?"),
    ("z", "--display `z`: write it as NAME=UNIT"),
])
def test_a_display_unit_must_fit_what_it_shows(cli, write, flag, says):
    r = cli("run", write("spool.spec", SPOOL), "--display", flag)
    assert r.code == 1 and says in r.err, r.err


def test_plot3d_draws_a_family_of_one_swept_parameter_as_surfaces(cli, write, tmp_path):
    path = write("lag.spec", NO_BLOCK.replace("    y = 2*x;\n", "    y = 2*x;\n    simulate { "
                                               "stop = 1; record = (x, y); sweep T = "
                                               "[0.1, 0.3, 0.5, 0.7]; }\n"))
    r = cli("run", path, "--plot3d", tmp_path / "s.png")
    assert r.code == 0, r.err
    assert (tmp_path / "s.png").stat().st_size > 10_000
    single = write("one.spec", FAST)
    r = cli("run", single, "--plot3d", tmp_path / "one.png")
    assert r.code == 1 and "--plot3d" in r.err and "sweeps no parameter" in r.err
    assert not (tmp_path / "one.png").exists()


DRIVEN = """
component Driven {
    param T = 0.1;
    param A = 2;
    var u, y, w;
    init y = 0;
    T*der(y) = u - y;
    w = A*ramp(time, 0, 1);
    simulate { stop = 2; output = 0.1; record = (u, y, w); }
}
"""

TABLE = "time,u,level\n0,0,1\n0.5,1,2\n1,1,3\n1.5,0,4\n"


def test_input_drives_an_open_variable_and_a_source_from_a_table(cli, write, tmp_path):
    import os

    path = write("driven.spec", DRIVEN)
    (tmp_path / "drive.csv").write_text(TABLE)
    out = tmp_path / "r.csv"
    here = os.getcwd()
    os.chdir(tmp_path)  # the table's path is relative to the working folder
    try:
        r = cli("run", path, "--input", "u=drive.csv", "--input", "w=drive.csv:level",
                "--out", out)
    finally:
        os.chdir(here)
    assert r.code == 0, r.err
    header, *rows = out.read_text().splitlines()
    table = {float(row.split(",")[0]): [float(v) for v in row.split(",")[1:]] for row in rows}
    # linear between rows, the end values outside: u at 0.3 is 0.6; w follows `level`
    assert table[0.3][0] == pytest.approx(0.6) and table[0.3][2] == pytest.approx(1.6)
    assert table[2.0][0] == 0 and table[2.0][2] == 4
    model = load(path)
    results = model.run(inputs={"u": str(tmp_path / "drive.csv")})
    assert results["u"][3, 0] == pytest.approx(0.6)


@pytest.mark.parametrize("flag, says", [
    ("y=drive.csv", "--input y: `y` is a state"),
    ("u=nope.csv", "--input u: table file"),
    ("u=drive.csv:uu", "has no column `uu`; its columns are `u`, `level`; did you mean `u`?"),
    ("u", "--input `u`: write it as NAME=FILE.csv"),
])
def test_an_input_that_cannot_be_driven_is_told_why(cli, write, tmp_path, flag, says):
    import os

    path = write("driven.spec", DRIVEN)
    (tmp_path / "drive.csv").write_text(TABLE)
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        r = cli("run", path, "--input", flag)
    finally:
        os.chdir(here)
    assert r.code == 1 and says in r.err, r.err


def test_an_input_may_not_set_aside_a_swept_parameter(cli, write, tmp_path):
    path = write("driven.spec", DRIVEN.replace("record = (u, y, w);",
                                               "record = (u, y, w); sweep A = [1, 2];"))
    (tmp_path / "drive.csv").write_text(TABLE)
    r = cli("run", path, "--input", f"w={tmp_path / 'drive.csv'}:u")
    assert r.code == 1 and "sets aside the swept parameter `A`" in r.err


def test_plot3d_shows_the_swept_parameter_in_its_display_unit(cli, write, tmp_path,
                                                             monkeypatch):
    from polesynth.runtime.engine import plots

    drawn = {}
    monkeypatch.setattr(plots, "_save", lambda fig, path: drawn.setdefault("fig", fig))
    path = write("lag.spec", NO_BLOCK.replace("param T = 0.5;", "param T = 0.5 [s];").replace(
        "    y = 2*x;\n", "    y = 2*x;\n    simulate { stop = 1; record = (x); "
        "sweep T = [0.1, 0.3, 0.5]; }\n"))
    r = cli("run", path, "--plot3d", tmp_path / "s.png", "--display", "T=ms")
    assert r.code == 0, r.err
    axis = drawn["fig"].axes[0]
    assert axis.get_ylabel() == "T [ms]"
    assert max(axis.get_ylim()) > 100  # up to 500 ms, not 0.5 s
