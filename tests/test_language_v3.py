"""Language v3 through the command line: built-in names free (the declaration wins), ..."""

from __future__ import annotations

import numpy as np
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


TERMINATES = """
component Fall {
    param g = 9.81;
    var h, v;
    init h = 1;
    der(h) = v;
    der(v) = -g;
    when h <= 0 { terminate("hit the ground"); }
    simulate { stop = 3; output = 0.01; record = (h); }
}
"""


@pytest.mark.parametrize("backend", ["native", "python"])
def test_terminate_says_when_and_why_in_the_summary_the_api_and_the_npz(cli, write, backend):
    import numpy as np

    from polesynth import load

    path = write("fall.spec", TERMINATES)
    at = (2 / 9.81) ** 0.5  # h = 1 - g t^2/2 reaches 0
    r = cli("run", path, "--backend", backend, "--out", path.with_suffix(".npz"))
    assert r.code == 0, r.err
    line = next(x for x in r.out.splitlines() if x.startswith("terminated at t = "))
    time, message = line[len("terminated at t = "):].split(" s: ")
    assert float(time) == pytest.approx(at, rel=1e-5) and message == "hit the ground"
    assert line == f"terminated at t = {float(time):.6g} s: hit the ground"
    data = np.load(path.with_suffix(".npz"))
    assert float(data["terminated_time"]) == pytest.approx(at, rel=1e-5)
    assert str(data["terminated_message"]) == "hit the ground"
    results = load(path).run(backend=backend)
    assert results.terminated[1] == "hit the ground"
    assert results.terminated[0] == pytest.approx(at, rel=1e-5)


def test_a_run_that_does_not_terminate_says_nothing_of_it(cli, write):
    from polesynth import load

    path = write("free.spec", TERMINATES.replace("stop = 3", "stop = 0.2"))
    r = cli("run", path)
    assert r.code == 0 and "terminated" not in r.out
    assert load(path).run().terminated is None


OPTION = """
component Heated {
    const Boolean useHeatPort = false "the heat port in use";
    param T = 300 [K];
    var T_port [K], Q_flow [W], loss [W], x;
    pole heatPort = (T_port, flow Q_flow);
    init x = 2;
    der(x) = -x;
    loss = x*x;
    0 = if useHeatPort then Q_flow + loss else T_port - T;
}

component Fixed {
    param T = 350 [K];
    var T_port [K], Q_flow [W];
    pole port = (T_port, flow Q_flow);
    T_port = T;
}

component Both {
    Heated alone;
    Heated cooled(useHeatPort = true);
    Fixed ambient;
    connect(cooled.heatPort, ambient.port);
    simulate { stop = 1; output = 0.5; record = (alone.T_port, ambient.Q_flow); }
}
"""


def test_a_boolean_constant_chooses_the_equations_when_compiling(cli, write):
    path = write("option.spec", OPTION)
    assert cli("check", path).err.count("warning") == 0
    out = path.with_suffix(".csv")
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    columns = dict(zip(header, data.T))
    assert list(columns["alone.T_port"]) == [300, 300, 300]
    x = 2 * np.exp(-columns["time"])
    assert columns["ambient.Q_flow"] == pytest.approx(x * x, rel=1e-4)  # the loss, into it
    r = cli("run", path, "--set", "alone.useHeatPort=true")
    assert r.code == 1 and "is a constant, fixed when compiling" in r.err


def test_a_boolean_constant_takes_a_boolean(cli, write):
    path = write("bad.spec", "component B {\n    const Boolean on = 1;\n    var x;\n    x = 1;\n}\n")
    r = cli("check", path)
    assert r.code == 1
    assert "bad.spec:2:24: error: a number where a Boolean is expected: `on` is a Boolean" in r.err
