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
