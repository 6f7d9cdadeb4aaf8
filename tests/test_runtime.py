"""Code generation and the runtime through `polesynth run` and `polesynth compile`, on small
dynamic specs with known solutions."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT, read_csv
from test_diagnostics import first


DECAY = """
    component Decay {{
        param tau = 0.5;
        var x;
        init x = 2;
        der(x) = -x/tau;
        simulate {{ stop = 2; output = 0.05; {settings} }}
    }}
"""


@pytest.mark.parametrize("settings,tolerance", [
    ("", 1e-5),
    ("method = rk4; step = 1e-3;", 1e-9),
    ("method = bdf; rtol = 1e-8; atol = 1e-10;", 1e-6),
    ("method = radau; rtol = 1e-8; atol = 1e-10;", 1e-6),
    ("method = rk45; rtol = 1e-8; atol = 1e-10;", 1e-6),
    ("method = euler; step = 1e-5;", 1e-4),
])
def test_exponential_decay_against_the_exact_solution(cli, write, tmp_path, settings, tolerance):
    path = write("decay.spec", DECAY.format(settings=settings))
    out = tmp_path / "d.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["time", "x"]
    exact = 2 * np.exp(-data[:, 0] / 0.5)
    assert np.max(np.abs(data[:, 1] - exact)) < tolerance * 2
    assert data[-1, 0] == pytest.approx(2) and len(data) == 41


OSCILLATOR = """
    /// x'' = a, where a comes out of a loop of two equations: x = cos(w t).
    component Oscillator {{
        param w = 1 [rad/s];
        var x, v, a, c;
        init x = 1;
        der(x) = v;
        der(v) = a;
        a + c = -w^2*x;
        a - c = -w^2*x;
        simulate {{ stop = 3; output = 0.01; record = (x, a); sweep w = [1, 2.5]; {settings} }}
    }}
"""


@pytest.mark.parametrize("settings", ["rtol = 1e-9; atol = 1e-12;", "method = rk4; step = 1e-3;"])
def test_oscillator_with_a_loop_swept_over_its_frequency(cli, write, tmp_path, settings):
    path = write("osc.spec", OSCILLATOR.format(settings=settings))
    out = tmp_path / "o.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["time", "x[w=1]", "x[w=2.5]", "a[w=1]", "a[w=2.5]"]
    t = data[:, 0]
    for column, w in ((1, 1.0), (2, 2.5)):
        assert np.max(np.abs(data[:, column] - np.cos(w * t))) < 1e-6
        assert np.max(np.abs(data[:, column + 2] + w**2 * np.cos(w * t))) < 1e-5
    assert "block 1: 2 equations" in cli("plan", path).out


def test_sources_match_their_definitions(cli, write, tmp_path):
    path = write("src.spec", """
        component Sources {
            var dummy, s, r, rs, tz, sn;
            der(dummy) = 0;
            s = step(time, 0.3);
            r = ramp(time, 0.2, 0.6);
            rs = ramp(time, 0.5, 0.5);
            tz = trapezoid(time, 0.1, 0.2, 0.3, 0.2);
            sn = sine(time, 2, 0.5);
            simulate { stop = 1; output = 0.01; method = rk4; step = 0.01; record = (s, r, rs, tz, sn); }
        }
    """)
    out = tmp_path / "s.csv"
    assert cli("run", path, "--out", out).code == 0
    _, data = read_csv(out)
    t = data[:, 0]
    ramp = lambda t, a, b: np.where(t < a, 0, np.where(t >= b, 1, (t - a) / max(b - a, 1e-300)))
    assert np.allclose(data[:, 1], (t >= 0.3 - 1e-12) * 1.0)
    assert np.allclose(data[:, 2], ramp(t, 0.2, 0.6))
    assert np.allclose(data[:, 3], (t >= 0.5 - 1e-12) * 1.0)
    assert np.allclose(data[:, 4], ramp(t, 0.1, 0.3) - ramp(t, 0.6, 0.8))
    assert np.allclose(data[:, 5], np.sin(2 * np.pi * 2 * t + 0.5))


def test_csv_columns_of_a_grid_and_of_a_monte_carlo_study(cli, write, tmp_path):
    path = write("g.spec", """
        component G {
            param a = 1;
            param b = 1;
            var x;
            der(x) = a - b*x;
            simulate { stop = 0.1; output = 0.05; sweep a = [1, 2]; sweep b = [7e6, 3]; }
        }
    """)
    out = tmp_path / "g.csv"
    assert cli("run", path, "--out", out).code == 0
    header, data = read_csv(out)
    # labels use format(v, ".12g"), as the contract says
    assert header == ["time", "x[a=1;b=7000000]", "x[a=1;b=3]", "x[a=2;b=7000000]", "x[a=2;b=3]"]
    path = write("mc.spec", """
        component MC {
            param a = 1;
            param b = 1;
            var x;
            der(x) = a - b*x;
            simulate { stop = 0.1; output = 0.05; seed = 4;
                       sweep a = normal(1, 0.1, 20); sweep b = uniform(1, 2, 20); }
        }
    """)
    out = tmp_path / "mc.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0 and "20 members (Monte Carlo)" in r.out and "mean" in r.out
    header, _ = read_csv(out)
    assert header == ["time"] + [f"x[#{k}]" for k in range(20)]
    npz = tmp_path / "mc.npz"
    assert cli("run", path, "--out", npz).code == 0
    saved = np.load(npz)
    assert saved["x"].shape == (3, 20) and saved["param:a"].shape == (20,)
    assert saved["summary:x:mean"] == pytest.approx(saved["x"][-1].mean())
    again = tmp_path / "again.npz"
    cli("run", path, "--out", again)
    assert np.array_equal(np.load(again)["param:b"], saved["param:b"])  # the seed decides


def test_set_replaces_a_sweep(cli, write, tmp_path):
    path = write("g.spec", "component G {\n param a = 1;\n var x;\n der(x) = a;\n"
                 " simulate { stop = 1; output = 0.5; sweep a = [1, 2, 3]; }\n}\n")
    r = cli("run", path, "--set", "a=5", "--out", tmp_path / "g.csv")
    assert r.code == 0 and "1 run" in r.out
    header, data = read_csv(tmp_path / "g.csv")
    assert header == ["time", "x"] and data[-1, 1] == pytest.approx(5)


def test_fixed_step_and_adaptive_agree_on_a_smooth_problem(cli, write, tmp_path):
    text = """
        component VdP {{
            param mu = 1;
            var x, y;
            init x = 2;
            der(x) = y;
            der(y) = mu*(1 - x^2)*y - x;
            simulate {{ stop = 5; output = 0.1; {s} }}
        }}
    """
    runs = {}
    for name, s in (("rk4", "method = rk4; step = 1e-3;"), ("lsoda", "rtol = 1e-9; atol = 1e-12;"),
                    ("radau", "method = radau; rtol = 1e-9; atol = 1e-12;")):
        path = write(f"{name}.spec", text.format(s=s))
        assert cli("run", path, "--out", tmp_path / f"{name}.csv").code == 0
        runs[name] = read_csv(tmp_path / f"{name}.csv")[1]
    assert np.max(np.abs(runs["rk4"] - runs["lsoda"])) < 1e-6
    assert np.max(np.abs(runs["radau"] - runs["lsoda"])) < 1e-6


def test_steady_initialisation(cli, write, tmp_path):
    path = write("s.spec", "component S {\n param k = 2;\n var x;\n der(x) = 3 - k*x;\n"
                 " simulate { stop = 1; output = 0.5; init = steady; }\n}\n")
    out = tmp_path / "s.csv"
    assert cli("run", path, "--out", out).code == 0
    _, data = read_csv(out)
    assert np.allclose(data[:, 1], 1.5)


def test_no_steady_state_is_an_error_at_the_setting(cli, write):
    path = write("s.spec", "component S {\n var x;\n init x = 1;\n der(x) = 1 + x^2;\n"
                 " simulate { stop = 1; init = steady; }\n}\n")
    r = cli("run", path)
    line, col, msg = first(r)
    assert r.code == 1 and (line, col) == (5, 23)
    assert msg.startswith("init = steady: no steady state found") and "x = " in msg


def test_plot_is_written(cli, write, tmp_path):
    path = write("decay.spec", DECAY.format(settings="sweep tau = [0.5, 1];"))
    for name in ("p.png", "p.svg"):
        r = cli("run", path, "--plot", tmp_path / name)
        assert r.code == 0 and (tmp_path / name).stat().st_size > 1000
    assert (tmp_path / "p.svg").read_text().lstrip().startswith("<?xml")
    assert cli("run", path, "--plot", tmp_path / "p.jpg").code == 1


def test_generated_module_runs_without_the_compiler(cli, write, tmp_path):
    path = write("decay.spec", DECAY.format(settings=""))
    model = tmp_path / "decay_model.py"
    assert cli("compile", path, "-o", model).code == 0
    source = model.read_text()
    assert "import polesynth.compiler" not in source and "decay.spec:" in source
    script = (
        "import sys\n"
        "sys.modules['polesynth.compiler'] = None\n"  # importing the compiler would fail
        "import decay_model as m\n"
        "p = m.parameters({})\n"
        "f = m.bind(p)\n"
        "print(f(0.0, [2.0])[0], m.initial_state(p))\n"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[0] == "-4.0"


@pytest.mark.parametrize("method", ["bdf", "radau", "lsoda"])
def test_implicit_methods_with_and_without_the_generated_jacobian(cli, write, tmp_path, method):
    # a stiff pair through a loop: the Jacobian comes from the generated code; with a host
    # function on the path there is none, and the integrator takes differences
    write("hosts.py", "def double(v):\n    return 2*v\n")
    body = ("param k = 1000;\n var x, y, a, b, c;\n init x = 1;\n init y = 1;\n"
            " der(x) = -k*a;\n a = x + 0.1*(c - a);\n c = a^3/(2*a^2);\n der(y) = -b;\n")
    analytic = write("a.spec", f"component A {{\n {body} b = 2*y;\n"
                     f" simulate {{ stop = 1; output = 0.25; method = {method}; }}\n}}\n")
    hosted = write("h.spec", f"component H {{\n {body} y -> b {{hosts.double}};\n"
                   f" simulate {{ stop = 1; output = 0.25; method = {method}; }}\n}}\n")
    for path, has in ((analytic, True), (hosted, False)):
        model = tmp_path / f"{path.stem}_model.py"
        assert cli("compile", path, "-o", model).code == 0
        assert f"HAS_JACOBIAN = {has}" in model.read_text()
        out = tmp_path / f"{path.stem}.csv"
        assert cli("run", path, "--out", out).code == 0
        header, data = read_csv(out)
        t = data[:, 0]
        assert np.allclose(data[:, header.index("y")], np.exp(-2 * t), rtol=1e-4, atol=1e-7)
        assert np.allclose(data[:, header.index("x")], np.exp(-1000 / 1.05 * t), atol=1e-6)


def test_generated_functions_work_on_floats_and_arrays(cli, write, tmp_path):
    path = write("osc.spec", OSCILLATOR.format(settings=""))
    model = tmp_path / "osc_model.py"
    assert cli("compile", path, "-o", model).code == 0
    namespace = {}
    exec(compile(model.read_text(), str(model), "exec"), namespace)
    states = namespace["STATES"]
    assert sorted(states) == ["v", "x"]
    x, v = states.index("x"), states.index("v")
    p = namespace["parameters"]({"w": np.array([1.0, 2.0])})
    f = namespace["bind"](p)
    batch_state = np.zeros((2, 2))
    batch_state[x] = 1.0
    batch = f(0.0, batch_state)
    assert np.allclose(batch[v], [-1.0, -4.0])  # der(v) = a = -w^2 x
    single_state = [0.0, 0.0]
    single_state[x] = 1.0
    single = namespace["bind"](namespace["parameters"]({"w": 2.0}))(0.0, single_state)
    assert float(single[v]) == pytest.approx(-4.0)


# ---- runs that fail -----------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["method = rk4; step = 0.01;", "method = rk45;",
                                    "method = bdf;", "method = radau;", "method = lsoda;"])
def test_failed_assertion_stops_the_run_with_place_and_time(cli, write, tmp_path, method):
    # the adaptive methods reject trial steps where the model does not hold; a trajectory that
    # really leaves it still stops there, with the model's own message
    path = write("a.spec", "component A {\n var x;\n der(x) = 1;\n assert x < 0.5 \"x ran away\";\n"
                 f" simulate {{ stop = 1; {method} }}\n}}\n")
    out = tmp_path / "a.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 1
    line, col, msg = first(r)
    assert (line, col) == (4, 2) and msg.startswith("assertion failed: x ran away at t = 0.5")
    assert not out.exists()


@pytest.mark.parametrize("simulate,setting,line_col,message", [
    ("stop = T; method = rk4; step = T/10;", "T=-1", (5, 13), "`stop` (-1) must be after"),
    ("stop = 1; method = rk4; step = T/10;", "T=-1", (5, 37), "`step` must be positive"),
    ("stop = 1; sweep k = normal(1, T, 3);", "T=-1", (5, 29),
     "sweep of `k`: the standard deviation must not be negative"),
    ("stop = 1; sweep k = linspace(0, 1, T);", "T=2.5", (5, 29),
     "sweep of `k`: the number of samples must be a whole number"),
])
def test_settings_that_depend_on_parameters_are_checked_at_their_place(
        cli, write, simulate, setting, line_col, message):
    path = write("s.spec", "component S {\n param T = 1;\n param k = 1;\n var x; der(x) = -k*x;\n"
                 f" simulate {{ {simulate} }}\n}}\n")
    r = cli("run", path, "--set", setting)
    assert r.code == 1
    line, col, msg = first(r)
    assert (line, col) == line_col and msg.startswith(message)


@pytest.mark.parametrize("sweep,label", [("[0.2, 0.4, 0.7]", "(for limit=0.4)"),
                                         ("linspace(0.1, 0.9, 9)", "(for limit=0.4)"),
                                         ("uniform(0.4, 0.45, 12)", "(for member #")])
def test_an_error_in_a_family_names_the_member(cli, write, sweep, label):
    # member by member (up to 8) and batched alike: which member broke the assertion
    path = write("f.spec", "component F {\n param limit = 1;\n var x;\n der(x) = 1;\n"
                 " assert x < 0.5 + (limit - 0.4)^2*100 \"x ran away\";\n"
                 f" simulate {{ stop = 1; sweep limit = {sweep}; }}\n}}\n")
    r = cli("run", path)
    line, col, msg = first(r)
    assert r.code == 1 and line == 5 and msg.startswith(f"assertion failed: x ran away {label}")


def test_assertion_on_a_variable_that_is_an_alias_of_another(cli, write, tmp_path):
    # `y = x` makes y an alias: the generated code reads x wherever y is used, checks too
    spec = ("component AL {{\n var x, y, z;\n init z = 1;\n der(z) = -y;\n y = x;\n"
            " x = 2*z;\n assert y < {limit} \"y too big\";\n"
            " simulate {{ stop = 1; record = (y); }}\n}}\n")
    fine = write("fine.spec", spec.format(limit=5))
    out = tmp_path / "fine.csv"
    assert cli("run", fine, "--out", out).code == 0
    header, data = read_csv(out)
    assert np.allclose(data[:, 1], 2 * np.exp(-2 * data[:, 0]), rtol=1e-4)
    r = cli("run", write("bad.spec", spec.format(limit=1)))
    line, col, msg = first(r)
    assert r.code == 1 and line == 7 and msg.startswith("assertion failed: y too big at t = 0")


def test_assertion_on_parameters_is_checked_before_the_run(cli, write):
    path = write("a.spec", "component A {\n param d = 1;\n var x;\n assert d > 0 \"d must be positive\";\n"
                 " der(x) = d;\n simulate { stop = 1; }\n}\n")
    assert cli("run", path).code == 0
    r = cli("run", path, "--set", "d=-1")
    assert r.code == 1 and "assertion failed: d must be positive" in r.err


def test_nan_names_the_variable_and_the_time(cli, write, tmp_path):
    path = write("n.spec", "component N {\n var x, z, w;\n der(x) = 1;\n z = sqrt(0.5 - x);\n"
                 " der(w) = z;\n simulate { stop = 1; method = rk4; step = 0.01; }\n}\n")
    r = cli("run", path, "--out", tmp_path / "n.csv")
    assert r.code == 1
    line, col, msg = first(r)
    assert line == 4 and msg.startswith("`z` is not a finite number") and "at t = 0.5" in msg
    assert not (tmp_path / "n.csv").exists()
    recorded = write("r.spec", "component N {\n var x, z;\n der(x) = 1;\n z = log(0.5 - x);\n"
                     " simulate { stop = 1; method = rk4; step = 0.01; record = (z); }\n}\n")
    r = cli("run", recorded, "--out", tmp_path / "r.csv")
    assert r.code == 1 and "`z` is not a finite number" in r.err
    assert not (tmp_path / "r.csv").exists()


def test_a_loop_that_does_not_converge(cli, write, tmp_path):
    path = write("c.spec", "component C {\n var x, y, s;\n der(s) = 1;\n"
                 " x^2 + y^2 = -1 - s;\n x = y;\n simulate { stop = 1; record = (x); }\n}\n")
    r = cli("run", path, "--out", tmp_path / "c.csv")
    assert r.code == 1
    assert "loop block 1" in r.err and "at t = 0" in r.err and "x =" in r.err
    assert "tried damped Newton from the last solution, then a homotopy from it" in r.err
    assert not (tmp_path / "c.csv").exists()


OPAMP = """
    /// An inverting amplifier, gain -R2/R1 = -10, of a limited op amp driven into saturation.
    component Inverting {{
        param A = 1e5;
        param Vmax = 15;
        param R1 = 1e3;
        param R2 = 1e4;
        var u, v_n, v_in, v_out, i1, i2, dummy;
        u = 3*sine(time, 1, 0);
        i1 = (u - v_n)/R1;
        i2 = (v_n - v_out)/R2;
        i1 = i2;
        v_in = 0 - v_n;
        v_out = max(-Vmax, min(Vmax, A*v_in));
        der(dummy) = 0;
        {tear}
        simulate {{ stop = 1; output = 0.01; record = (v_out); }}
    }}
"""


def test_a_saturating_amplifier_converges_whatever_the_tear(cli, write, tmp_path):
    """With the current as the tear, damped Newton jumps between the saturated branches; the
    homotopy from the last solution follows the root."""
    outputs = []
    for tear in ("", "tear i1;"):
        out = tmp_path / f"o{len(outputs)}.csv"
        r = cli("run", write("amp.spec", OPAMP.format(tear=tear)), "--out", out)
        assert r.code == 0, r.err
        header, data = read_csv(out)
        outputs.append(data[:, 1])
        t = data[:, 0]
        gain = -10 / (1 + 11 / 1e5)  # closed loop, with the op amp's finite gain
        assert np.allclose(data[:, 1], np.clip(3 * gain * np.sin(2 * np.pi * t), -15, 15),
                           atol=1e-6)
    assert np.allclose(outputs[0], outputs[1], atol=1e-9)


def test_an_exception_in_a_host_function(cli, write, tmp_path):
    write("hosts.py", "def boom(x):\n    raise ValueError('no good')\n")
    path = write("h.spec", "component H {\n var x, y;\n der(x) = 1;\n x -> y {hosts.boom};\n"
                 " simulate { stop = 1; record = (y); }\n}\n")
    r = cli("run", path, "--out", tmp_path / "h.csv")
    assert r.code == 1
    line, col, msg = first(r)
    assert line == 4 and "host function `hosts.boom` raised ValueError: no good" in msg
    assert not (tmp_path / "h.csv").exists()


@pytest.mark.parametrize("method", ["rk4; step = 0.01", "lsoda", "bdf"])
def test_the_progress_bar_moves_with_the_time(write, method):
    import io

    from polesynth import load
    from polesynth.cli.progress import Progress
    from polesynth.runtime.simulation import run

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    path = write("p.spec", DECAY.format(settings=f"method = {method};"))
    stream = Terminal()
    bar = Progress("Decay", stream)
    bar.DELAY = 0.0
    with bar:
        run(load(str(path)).module, {}, progress=bar)
    shown = [frame for frame in stream.getvalue().split("\r") if "%" in frame]
    assert len(shown) >= 40  # one per recorded sample
    assert "100.0%" in shown[-1] and stream.getvalue().endswith("\r\033[K")


def test_python_api(tmp_path):
    from polesynth import load

    model = load(str(ROOT / "specs" / "examples" / "decay.spec"))
    results = model.run(tau=0.25)
    assert results["x"].shape == (201, 1)
    assert results["x"][-1, 0] == pytest.approx(2 * math.exp(-8), rel=1e-4)
    family = model.run()
    assert family.members.labels == ["tau=0.5", "tau=1"]


def test_batched_and_member_by_member_runs_agree(cli, write, tmp_path):
    # more than 8 members run as arrays; 8 or fewer member by member on floats
    path = write("osc.spec", OSCILLATOR.format(settings="method = rk4; step = 1e-3;").replace(
        "sweep w = [1, 2.5];", "sweep w = linspace(1, 2.5, 12);"))
    assert cli("run", path, "--out", tmp_path / "batch.csv").code == 0
    header, batch = read_csv(tmp_path / "batch.csv")
    for column in (1, 12):
        w = float(header[column].split("=")[1].rstrip("]"))
        assert cli("run", path, "--set", f"w={w}", "--out", tmp_path / "one.csv").code == 0
        _, single = read_csv(tmp_path / "one.csv")
        assert np.allclose(single[:, 1], batch[:, column], rtol=0, atol=1e-12)


@pytest.mark.parametrize("n", [12, 200])
def test_steady_initialisation_of_many_states(cli, write, tmp_path, n):
    """init = steady used to fail from 8 states on (np.broadcast takes 64 arrays at most)."""
    path = write("many.spec", f"""
        component Many {{
            const N = {n};
            param k[N] = 2;
            var x[N];
            der(x[1]) = 1 - k[1]*x[1];
            for i in 2:N {{ der(x[i]) = x[i - 1] - k[i]*x[i]; }}
            simulate {{ stop = 0.1; output = 0.05; init = steady; record = (x[1], x[N]); }}
        }}
    """)
    out = tmp_path / "m.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert np.allclose(data[:, 1], 0.5) and np.allclose(data[:, 2], 0.5 ** n)


LEFTOVER = """
    component Redundant {{
        var x, y;
        der(x) = -x;
        y = 2*x;
        y = x + {other};
        init x = 1;
        simulate {{ stop = 1; }}
    }}
"""


def test_a_left_over_equation_is_checked_at_every_sample(cli, write, tmp_path):
    r = cli("run", write("ok.spec", LEFTOVER.format(other="x")))
    assert r.code == 0 and "left over" not in r.err
    out = tmp_path / "bad.csv"
    r = cli("run", write("bad.spec", LEFTOVER.format(other="x*(1 + time)")), "--out", out)
    assert r.code == 1 and not out.exists()
    line, column, message = first(r)
    assert (line, column) == (5, 5)
    assert message.startswith("this equation does not hold: its variables are all computed by "
                              "other equations, and `0 = y - x - x*(1 + time)` is ")
    assert "at t = 0.001 s" in message


def test_a_missing_steady_state_names_the_derivative_that_cannot_settle(cli, write):
    path = write("push.spec", """
        component Push {
            param F = 2;
            var x, v;
            init x = 0;
            der(x) = v;
            der(v) = F;
            simulate { stop = 1; init = steady; }
        }
    """)
    r = cli("run", path)
    assert r.code == 1
    assert "no state moves der(v) = 2 (its equation at " in r.err
    assert "push.spec:6) (its derivative depends on no state)" in r.err
