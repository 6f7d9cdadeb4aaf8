"""Language v3 through the command line: built-in names free (the declaration wins), ..."""

from __future__ import annotations

import pytest

from conftest import read_csv, values

NAMES = """
component Source {
    param amplitude = 2;
    var y;
    y = amplitude*pulse(time, 0.5, 1, 0);
}

component Ball {
    param e = 0.8;
    param pi = 3;
    fn ramp(x) = 10*x;
    fn sin(x) = x + 1;
    Source pulse(amplitude = 3);
    var step, x;
    init x = 1;
    step = e + pi + ramp(1) + sin(0) + exp(0);
    der(x) = -x + pulse.y;
    simulate { stop = 0.8; output = 0.1; record = (step, pulse.y, x); }
}
"""


def test_a_declaration_takes_a_built_in_name_and_wins_in_its_scope(cli, write):
    path = write("names.spec", NAMES)
    assert cli("check", path).code == 0
    r = cli("run", path, "--out", path.with_suffix(".csv"))
    assert r.code == 0, r.err
    header, data = read_csv(path.with_suffix(".csv"))
    columns = dict(zip(header, data.T))
    # e = 0.8, pi = 3, the component's ramp and sin, the built-in exp
    assert list(columns["step"]) == pytest.approx([0.8 + 3 + 10 + 1 + 1] * len(data))
    # an instance named pulse does not hide the built-in source from calls
    assert list(columns["pulse.y"][:5]) == pytest.approx([3, 3, 3, 3, 3])
    assert list(columns["pulse.y"][6:]) == pytest.approx([0, 0, 0])


def test_a_goal_reads_a_parameter_named_like_a_constant(cli, write):
    path = write("g.spec", """
        component G {
            param e = 2;
            var y, x;
            y = e*x;
            goal x -> y;
        }
    """)
    r = cli("compute", path, "--set", "x=3")
    assert r.code == 0, r.err
    assert values(r.out)["y"] == pytest.approx(6)
