"""The analyses through the command line: linearize, freqresp, steady and fit, on closed forms,
on the servovalve, and on bad input."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from conftest import LIBRARY, ROOT, read_csv
from test_diagnostics import first

LAG = """
/// A first-order lag with gain K: tau*der(y) = K*u - y, its input left open.
component Lag {
    param tau = 0.05 [s];
    param K = 2;
    var u [V], y [V];
    tau*der(y) = K*u - y;
}
"""

OSCILLATOR = """
/// A mass on a spring and a damper, driven by a force F (left open).
component Oscillator {
    param m = 2 [kg];
    param k = 800 [N/m];
    param c = 8 [N*s/m];
    var x [m], v [m/s], F [N];
    der(x) = v;
    m*der(v) = F - k*x - c*v;
}
"""

TWO_BY_TWO = """
component Mimo {
    var x1, x2, u1, u2, y1, y2;
    der(x1) = -2*x1 + x2 + 3*u1;
    der(x2) = -x2 + 0.5*u2 - u1;
    y1 = x1 + 4*u2;
    y2 = 2*x1 - x2;
}
"""

SERVOVALVE = LIBRARY / "servovalve" / "servovalve.spec"


def linear(cli, path, *extra):
    r = cli("linearize", path, "--format", "json", *extra)
    assert r.code == 0, r.err
    return json.loads(r.out)


def crossings(out: str) -> dict[str, float | None]:
    found = {}
    for label in ("-3 dB", "-90 deg"):
        line = next(l for l in out.splitlines() if l.startswith(label))
        found[label] = float(line.split(" at ")[1].split()[0]) if " at " in line else None
    return found


def test_a_two_input_two_output_system_exactly(cli, write):
    got = linear(cli, write("mimo.spec", TWO_BY_TWO), "--output", "y1", "--output", "y2")
    assert got["states"] == ["x1", "x2"] and got["inputs"] == ["u1", "u2"]
    assert got["outputs"] == ["y1", "y2"]
    assert got["A"] == [[-2, 1], [0, -1]]
    assert got["B"] == [[3, 0], [-1, 0.5]]
    assert got["C"] == [[1, 0], [2, -1]]
    assert got["D"] == [[0, 4], [0, 0]]
    assert sorted(got["eigenvalues"]) == [[-2, 0], [-1, 0]]


def test_the_json_is_one_object_with_the_named_keys(cli, write):
    got = linear(cli, write("lag.spec", LAG))
    assert set(got) == {"states", "inputs", "outputs", "A", "B", "C", "D", "eigenvalues"}
    assert got["inputs"] == ["u"] and got["outputs"] == ["y"] and got["states"] == ["y"]


def test_a_mass_spring_damper_eigenvalues_and_resonance(cli, write, tmp_path):
    path = write("osc.spec", OSCILLATOR)
    got = linear(cli, path, "--output", "x")
    m, k, c = 2, 800, 8
    wn, zeta = math.sqrt(k / m), c / (2 * math.sqrt(k * m))
    expected = sorted([[-zeta * wn, s * wn * math.sqrt(1 - zeta**2)] for s in (-1, 1)])
    assert np.allclose(sorted(got["eigenvalues"]), expected, rtol=1e-12)
    r = cli("linearize", path)
    assert r.code == 0
    assert f"{format(wn / (2 * math.pi), '.4g')} Hz" in r.out and "damping 0.1" in r.out
    out = tmp_path / "resp.csv"
    r = cli("freqresp", path, "--input", "F", "--output", "x", "--from", "1", "--to", "10",
            "--points", "2001", "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["frequency", "magnitude_db", "phase_deg"]
    peak = data[np.argmax(data[:, 1]), 0]
    assert peak == pytest.approx(wn * math.sqrt(1 - 2 * zeta**2) / (2 * math.pi), rel=2e-3)
    # the phase passes -90 degrees at the natural frequency
    assert crossings(r.out)["-90 deg"] == pytest.approx(wn / (2 * math.pi), rel=1e-3)


def test_a_first_order_lag_crosses_at_its_corner(cli, write, tmp_path):
    path = write("lag.spec", LAG)
    out = tmp_path / "lag.csv"
    r = cli("freqresp", path, "--input", "u", "--output", "y", "--out", out, "--plot",
            tmp_path / "bode.png")
    assert r.code == 0, r.err
    corner = 1 / (2 * math.pi * 0.05)
    # located on the model itself, not interpolated on the grid
    assert crossings(r.out)["-3 dB"] == pytest.approx(corner, rel=2e-6)
    assert "-90 deg: none between" in r.out  # a first-order lag only tends to -90
    assert "static gain: 2 [V/V]" in r.out
    _, data = read_csv(out)
    at = np.interp(math.log10(corner), np.log10(data[:, 0]), data[:, 2])
    assert at == pytest.approx(-45, abs=0.05)
    assert (tmp_path / "bode.png").stat().st_size > 0
    assert data[0, 1] == pytest.approx(20 * math.log10(2), abs=0.01)  # the gain K at low f


def test_the_servovalve_linear_model_against_central_differences(cli, tmp_path):
    from polesynth.compiler.build import compile_bench
    from polesynth.runtime.experiments.analysis import bench_values, linearize

    model = compile_bench(str(SERVOVALVE), "Servovalve", ["U"], None).module
    lin = linearize(model, {"U": 4.0})
    values = bench_values(model, {"U": 4.0})

    def f(x, u):
        p = model.parameters({**values, "op(U)": u})
        der, rec = model.bind(p)(lin.t, list(x), "record")
        return np.array(list(der) + list(rec[:len(model.OUTPUTS)]), dtype=float)

    full = np.hstack([np.block([[lin.A, lin.B], [lin.C, lin.D]])])
    columns = []
    for j in range(len(lin.states) + 1):
        point, u = lin.x.copy(), float(lin.u[0])
        h = 1e-4 * (max(abs(point[j]), 1e-3) if j < len(lin.states) else abs(u))
        up, down = point.copy(), point.copy()
        if j < len(lin.states):
            up[j] += h
            down[j] -= h
            columns.append((f(up, u) - f(down, u)) / (2 * h))
        else:
            columns.append((f(point, u + h) - f(point, u - h)) / (2 * h))
    differences = np.column_stack(columns)
    scale = np.abs(full).max(axis=1, keepdims=True)
    assert np.all(np.abs(full - differences) <= 1e-6 * scale)


def test_the_servovalve_by_simulation_at_small_amplitude_matches_the_linear_model(cli, tmp_path):
    common = ["--component", "Servovalve", "--input", "U", "--output", "z", "--at", "U=4",
              "--from", "1", "--to", "60", "--points", "7"]
    linear_csv, simulated_csv = tmp_path / "l.csv", tmp_path / "s.csv"
    r = cli("freqresp", SERVOVALVE, *common, "--out", linear_csv)
    assert r.code == 0, r.err
    minus_90 = crossings(r.out)["-90 deg"]
    r = cli("freqresp", SERVOVALVE, *common, "--amplitude", "0.01", "--out", simulated_csv)
    assert r.code == 0, r.err
    assert "by simulation at amplitude 0.01" in r.out
    _, lin = read_csv(linear_csv)
    _, sim = read_csv(simulated_csv)
    upto = lin[:, 0] <= minus_90
    assert np.all(np.abs(sim[upto, 1] - lin[upto, 1]) < 0.5)
    assert np.all(np.abs(sim[upto, 2] - lin[upto, 2]) < 5)


def test_linearize_at_a_time_of_a_run(cli, write):
    path = write("ramp.spec", LAG + """
    component Driven {
        Lag lag;
        lag.u = 3*time;
        simulate { stop = 1; record = (lag.y); }
    }
    """)
    got = linear(cli, path, "--input", "lag.u", "--time", "0.5")
    assert got["A"] == [[-20.0]] and got["B"] == [[40.0]]
    r = cli("linearize", path, "--input", "lag.u", "--time", "0.5")
    # the input follows its source: 1.5 at t = 0.5
    assert "at a time of its run, t = 0.5 s" in r.out and "lag.u = 1.5 V" in r.out


def test_demoted_states_do_not_appear(cli, write):
    path = write("gear.spec", """
    component Gear {
        param Ja = 1;
        param Jb = 2;
        param ratio = 10;
        var phi_a, phi_b, w_a, w_b, tau_a, tau_b, T;
        der(phi_a) = w_a;
        der(phi_b) = w_b;
        Ja*der(w_a) = T + tau_a;
        Jb*der(w_b) = tau_b;
        phi_a = ratio*phi_b;
        ratio*tau_a + tau_b = 0;
    }
    """)
    got = linear(cli, path, "--output", "w_a")
    assert got["states"] == ["phi_b", "w_b"] and got["inputs"] == ["T"]
    # T accelerates w_b by ratio/(Jb + ratio^2 Ja), and w_a is ratio times w_b
    assert got["B"][1][0] == pytest.approx(10 / (2 + 100))
    assert got["C"] == [[0, 10]]


def test_a_host_function_linearizes_by_differences(cli, write):
    write("hosts.py", "def double(v):\n    return 2*v\n")
    path = write("h.spec", """
    component H {
        var x, u, y;
        u -> y {hosts.double};
        der(x) = y - x;
    }
    """)
    r = cli("linearize", path, "--output", "x")
    assert r.code == 0, r.err
    assert "by central differences: a host function has no derivatives" in r.out
    got = linear(cli, path, "--output", "x")
    assert got["A"][0][0] == pytest.approx(-1, rel=1e-6)
    assert got["B"][0][0] == pytest.approx(2, rel=1e-6)


def test_the_npz_holds_the_matrices_and_names(cli, write, tmp_path):
    out = tmp_path / "lin.npz"
    r = cli("linearize", write("mimo.spec", TWO_BY_TWO), "--output", "y2", "--out", out)
    assert r.code == 0, r.err
    data = np.load(out)
    assert list(data["states"]) == ["x1", "x2"] and list(data["outputs"]) == ["y2"]
    assert np.array_equal(data["C"], [[2, -1]])


def test_the_static_characteristic_of_the_servovalve(cli, tmp_path):
    out = tmp_path / "steady.csv"
    r = cli("steady", SERVOVALVE, "--component", "Servovalve", "--sweep",
            "U=linspace(-10, 10, 9)", "--record", "z,I", "--out", out, "--plot",
            tmp_path / "st.png")
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header == ["U", "z", "I"]
    # symmetric about the null, and the current is U/R
    assert np.allclose(data[:, 1], -data[::-1, 1], atol=1e-12)
    assert np.allclose(data[:, 2], data[:, 0] / 200, rtol=1e-9)
    # the slope at the null is the linear model's static gain
    lin = linear(cli, SERVOVALVE, "--component", "Servovalve", "--output", "z")
    A, B, C = (np.array(lin[k]) for k in "ABC")
    gain = float(-(C @ np.linalg.solve(A, B))[0, 0])
    assert (data[5, 1] - data[3, 1]) / 5 == pytest.approx(gain, rel=1e-3)


def test_a_steady_state_equals_the_end_of_a_long_run(cli, write, tmp_path):
    path = write("osc.spec", OSCILLATOR.replace("}\n", "") + """
        F = 40;
        simulate { stop = 20; record = (x); }
    }
    """)
    r = cli("run", path, "--out", tmp_path / "run.csv")
    assert r.code == 0, r.err
    _, run = read_csv(tmp_path / "run.csv")
    r = cli("steady", path, "--sweep", "k=[800]", "--out", tmp_path / "st.csv")
    assert r.code == 0, r.err
    _, st = read_csv(tmp_path / "st.csv")
    assert st[0, 1] == pytest.approx(run[-1, 1], rel=1e-6) == pytest.approx(40 / 800)


def test_no_steady_state_is_an_error(cli, write):
    path = write("nosteady.spec", """
    component N {
        param a = -1;
        var x;
        der(x) = a - x^2;
        init x = 1;
    }
    """)
    r = cli("steady", path, "--sweep", "a=[1, -1]")
    assert r.code == 1
    assert "no steady state at a = -1" in r.err and "Traceback" not in r.err


@pytest.mark.parametrize("args, message", [
    (["linearize", "--output", "nosuch"], "--output nosuch: no variable named `nosuch`"),
    (["linearize", "--output", "K"], "`K` is a parameter; an output is a variable"),
    (["linearize", "--input", "y"], "--input y: `y` is a state"),
    (["linearize", "--input", "tau"], "`tau` is a parameter; an input is a variable"),
    (["linearize", "--at", "nosuch=1"], "no parameter or input named `nosuch`"),
    (["freqresp", "--input", "u", "--output", "y", "--from", "10", "--to", "1"],
     "the range runs from a positive frequency up to a higher one"),
    (["steady", "--sweep", "tau=range(1)"], "is neither linspace(a, b, n) nor a list"),
])
def test_bad_arguments_are_clear_errors(cli, write, args, message):
    path = write("lag.spec", LAG)
    r = cli(args[0], path, *args[1:])
    assert r.code == 1 and message in r.err, r.err
    assert "Traceback" not in r.err and "internal error" not in r.err


def test_an_input_that_the_plan_computes_is_an_error_at_its_equation(cli, write):
    path = write("lag.spec", LAG.replace("}\n", "") + """
        var w;
        w = 2*y;
        der(u) = -w;
    }
    """.replace("var u [V], y [V];", ""))
    r = cli("linearize", path, "--input", "w")
    assert r.code == 1
    assert first(r)[2].startswith("--input w: `w` is computed by the plan (it depends on the "
                                  "states)")


# ---- fit ---------------------------------------------------------------------------------------

DAMPED = """
component Damped {
    param k = 40 [N/m];
    param c = 1.2 [N*s/m];
    param m = 1 [kg];
    var x [m], v [m/s];
    init x = 0.1;
    der(x) = v;
    m*der(v) = -k*x - c*v;
    simulate { stop = 3; output = 0.02; record = (x); }
}
"""


def test_a_fit_recovers_the_parameters_within_three_standard_errors(cli, write, tmp_path):
    path = write("damped.spec", DAMPED)
    r = cli("run", path, "--out", tmp_path / "truth.csv")
    assert r.code == 0
    header, data = read_csv(tmp_path / "truth.csv")
    rng = np.random.default_rng(7)
    noisy = data[:, 1] + 0.01 * np.std(data[:, 1]) * rng.standard_normal(len(data))
    with open(tmp_path / "measured.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time", "x"])
        out.writerows(zip(data[:, 0], noisy))
    r = cli("fit", path, "--data", tmp_path / "measured.csv", "--param", "k=28:1:100",
            "--param", "c=1.56", "--plot", tmp_path / "fit.png")
    assert r.code == 0, r.err
    fitted = {}
    for line in r.out.splitlines():
        if "+-" in line:
            name, _, rest = line.strip().partition(" = ")
            value, _, se = rest.partition(" +- ")
            fitted[name.strip()] = (float(value), float(se.split()[0]))
    for name, truth in (("k", 40), ("c", 1.2)):
        value, se = fitted[name]
        assert 0 < se < 0.05 * truth and abs(value - truth) < 3 * se
    assert (tmp_path / "fit.png").stat().st_size > 0


def test_a_family_fits_several_experiments_at_once(cli, write, tmp_path):
    path = write("damped.spec", DAMPED.replace("record = (x);", "record = (x); sweep m = [1, 2];"))
    r = cli("run", path, "--out", tmp_path / "truth.csv")
    assert r.code == 0
    r = cli("fit", path, "--data", tmp_path / "truth.csv", "--param", "k=30")
    assert r.code == 0, r.err
    assert "to 2 columns" in r.out
    value = float(next(l for l in r.out.splitlines() if l.strip().startswith("k =")).split()[2])
    assert value == pytest.approx(40, rel=1e-4)


def test_data_without_the_recorded_columns_is_an_error(cli, write, tmp_path):
    path = write("damped.spec", DAMPED)
    (tmp_path / "bad.csv").write_text("time,y\n0,1\n1,2\n")
    r = cli("fit", path, "--data", tmp_path / "bad.csv", "--param", "k")
    assert r.code == 1
    assert "the data have none of the recorded columns: a run writes `x`" in r.err
    (tmp_path / "notime.csv").write_text("t,x\n0,1\n")
    r = cli("fit", path, "--data", tmp_path / "notime.csv", "--param", "k")
    assert r.code == 1 and "one of them is `time`" in r.err
    r = cli("fit", path, "--data", tmp_path / "bad.csv", "--param", "kk")
    assert r.code == 1 and "no parameter named `kk`" in r.err


def test_a_model_without_states_linearizes_to_its_gains(cli):
    got = linear(cli, ROOT / "specs" / "examples" / "resistors.spec")
    assert got["states"] == [] and got["inputs"] == ["u_in", "u_out"]
    assert got["outputs"] == ["i"] and got["A"] == []
    assert np.allclose(got["D"], [[1 / 400, -1 / 400]], rtol=1e-12)


def test_a_fit_from_several_starts_leaves_a_local_minimum_and_a_bad_one_is_told(cli, write,
                                                                                 tmp_path):
    path = write("damped.spec", DAMPED.replace("c = 1.2", "c = 0.2").replace("stop = 3",
                                                                               "stop = 6"))
    r = cli("run", path, "--out", tmp_path / "truth.csv")
    assert r.code == 0
    header, data = read_csv(tmp_path / "truth.csv")
    rng = np.random.default_rng(3)
    noisy = data[:, 1] + 0.01 * np.std(data[:, 1]) * rng.standard_normal(len(data))
    with open(tmp_path / "measured.csv", "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time", "x"])
        out.writerows(zip(data[:, 0], noisy))
    stuck = cli("fit", path, "--data", tmp_path / "measured.csv", "--param", "k=4:1:100")
    assert stuck.code == 0, stuck.err
    k = float(next(l for l in stuck.out.splitlines() if l.strip().startswith("k =")).split()[2])
    assert abs(k - 40) > 5  # a local minimum, far from the truth
    assert "unreliable" in stuck.out and "the residuals are" in stuck.err
    found = cli("fit", path, "--data", tmp_path / "measured.csv", "--param", "k=4:1:100",
                "--starts", "8")
    assert found.code == 0, found.err
    line = next(l for l in found.out.splitlines() if l.strip().startswith("k ="))
    value, se = float(line.split()[2]), float(line.split()[4])
    assert abs(value - 40) < 3 * se and "unreliable" not in found.out and not found.err
    assert "8 start points" in found.out


SPEED_DRIVE = """
/// A shaft whose speed follows a reference through a P controller; its angle integrates freely.
component Drive {
    param J = 0.01 [kg*m^2];
    param K = 0.5 [N*m*s];
    var w_ref [rad/s], w [rad/s], phi [rad];
    der(phi) = w;
    J*der(w) = K*(w_ref - w);
}
"""


def test_a_free_integrator_the_output_does_not_see_leaves_a_static_gain(cli, write):
    path = write("drive.spec", SPEED_DRIVE)
    r = cli("freqresp", path, "--input", "w_ref", "--output", "w", "--at", "w_ref=10")
    assert r.code == 0, r.err
    assert "static gain: 1 [rad/s/rad/s]" in r.out or "static gain: 1 " in r.out
    corner = 0.5 / 0.01 / (2 * math.pi)  # K/J
    assert crossings(r.out)["-3 dB"] == pytest.approx(corner, rel=2e-6)


def test_a_measured_response_keeps_the_branch_of_the_linear_models_phase(cli, write, tmp_path):
    path = write("osc.spec", OSCILLATOR.replace("c = 8", "c = 0.8"))
    out = tmp_path / "measured.csv"
    r = cli("freqresp", path, "--input", "F", "--output", "x", "--from", "10", "--to", "40",
            "--points", "4", "--amplitude", "1", "--out", out)
    assert r.code == 0, r.err
    _, data = read_csv(out)
    # above the resonance (3.2 Hz) the phase of a second-order lag tends to -180, never +
    assert np.all(data[:, 2] < -170) and np.all(data[:, 2] > -181)


def test_a_free_angle_is_left_out_of_the_steady_state_and_said(cli, write):
    path = write("drive.spec", SPEED_DRIVE)
    r = cli("linearize", path, "--input", "w_ref", "--at", "w_ref=10")
    assert r.code == 0, r.err
    assert "note: `phi` left out of the steady state" in r.err
    assert "w = 10" in r.out  # the speed settles at its reference
    r = cli("steady", path, "--sweep", "w_ref=linspace(0, 10, 3)")
    assert r.code == 0, r.err
    assert "note: `phi` left out of the steady state" in r.err


def test_freqresp_at_a_time_of_a_run(cli, write):
    path = write("lag.spec", LAG.replace("tau*der(y) = K*u - y;",
                                        "tau*der(y) = K*u - y;\n    init y = 1;\n"
                                        "    simulate { stop = 1; }"))
    r = cli("freqresp", path, "--input", "u", "--output", "y", "--time", "0.1")
    assert r.code == 0, r.err
    assert crossings(r.out)["-3 dB"] == pytest.approx(1 / (2 * math.pi * 0.05), rel=2e-6)
    r = cli("freqresp", path, "--input", "u", "--output", "y", "--time", "0.1",
            "--amplitude", "1")
    assert r.code == 1 and "leave out one of the two" in r.err


THERMOSTAT = """
component Room {
    param C = 1e5 [J/K];
    param G = 50 [W/K];
    param Ta = 278.15 [K];
    param P = 2000 [W];
    param Tset = 293.15 [K];
    var T [K], Q [W];
    discrete Boolean on = false;
    init T = 288.15;
    on = T < Tset;
    Q = if on then P else 0;
    C*der(T) = Q - G*(T - Ta);
    simulate { stop = 7200; record = (T, on); }
}
"""


def test_the_analyses_hold_a_discrete_variable_at_its_value_after_the_start(cli, write):
    path = write("room.spec", THERMOSTAT)
    got = linear(cli, path, "--output", "T")
    # `on` is no state: the room alone, with the heater on as the start made it (T < Tset)
    assert got["states"] == ["T"]
    assert got["A"] == [[pytest.approx(-50 / 1e5)]]
    r = cli("linearize", path, "--output", "T")
    assert "T = 318.15" in r.out  # Ta + P/G, the heater held on
    r = cli("steady", path, "--sweep", "P=[1000, 2000]")
    assert r.code == 0, r.err


def test_a_missing_steady_state_points_at_the_equations(cli, write):
    """der(v) = F + x^2 - 0.1 v has no root for F > 0; x feeds it, although d/dx is 0 at
    x = 0: a structural dependence, so x is not held as a free state."""
    path = write("push.spec", """
component Push {
    param F = 2;
    var x, v, push;
    init x = 0; init v = 0;
    der(x) = v;
    push = F + x*x;
    der(v) = push - 0.1*v;
    simulate { stop = 1; }
}
""")
    r = cli("linearize", path)
    assert r.code == 1
    assert "left out of the steady state" not in r.err
    assert "no steady state at this operating point" in r.err
    assert "der(v) = 2 (its equation at " in r.err and "push.spec:7)" in r.err
