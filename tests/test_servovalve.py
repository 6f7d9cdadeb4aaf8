"""The servovalve of the paper: the properties of the model page, and the paper's own
statements about its Figs. 4 to 7, checked on the project's runs."""

from __future__ import annotations

import csv
import math
import re

import numpy as np
import pytest

from conftest import ROOT, SPECS, read_csv, values
from test_diagnostics import first

CASES = ROOT / "tests" / "specs" / "servovalve_cases.spec"
FIGS = SPECS / "servovalve"


def run(cli, tmp_path, spec, *args, component=None):
    out = tmp_path / "run.csv"
    extra = ("--component", component) if component else ()
    r = cli("run", spec, *extra, "--out", out, *args)
    assert r.code == 0, r.err
    with open(out) as f:
        rows = list(csv.reader(f))
    data = np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def settled(tmp_path_factory):
    """Fig. 4 at 2 V, run for 0.3 s, and the steady-state solve of the same spec."""
    from polesynth import load

    dynamic = load(str(CASES), "Settle").run({"Uamp": 2})
    steady = load(str(CASES), "Steady").run()
    return dynamic, steady


def test_rest_stays_at_rest(cli, tmp_path):
    r = run(cli, tmp_path, CASES, component="Rest")
    assert np.max(np.abs(r["sv.z"])) < 1e-12      # the stroke is about 1e-4 m
    assert np.max(np.abs(r["sv.h"])) < 1e-15      # the flapper shift about 1e-7 m
    assert np.max(np.abs(r["sv.dp"])) < 1e-3      # the pressures about 1e7 Pa


def test_the_dynamics_settle_to_the_steady_state_solve(settled):
    dynamic, steady = settled
    z_end = dynamic["sv.z"][-1, 0]
    z_steady = steady["sv.z"][-1, 1]  # the member Uamp = 2
    assert z_end == pytest.approx(z_steady, rel=1e-3)
    assert dynamic["sv.h"][-1, 0] == pytest.approx(steady["sv.h"][-1, 1], rel=1e-2)


def test_small_signal_linearity(settled):
    _, steady = settled
    z1, z2 = steady["sv.z"][-1, 0], steady["sv.z"][-1, 1]
    assert z2 / z1 == pytest.approx(2, rel=0.02)


def test_antisymmetry_in_the_voltage(settled):
    _, steady = settled
    z_plus, z_minus = steady["sv.z"][-1, 0], steady["sv.z"][-1, 2]
    assert z_minus == pytest.approx(-z_plus, rel=1e-6)
    assert steady["sv.h"][-1, 2] == pytest.approx(-steady["sv.h"][-1, 0], rel=1e-6)


def test_steady_spool_displacement_is_roughly_proportional_to_the_current(settled):
    _, steady = settled
    ratio = steady["sv.z"][-1] / steady["sv.I"][-1]
    assert np.ptp(ratio) / np.mean(ratio) < 0.02


def test_the_network_conserves_flow(settled):
    dynamic, _ = settled
    q1, q8 = dynamic["sv.nf.qV1"][:, 0], dynamic["sv.nf.qV8"][:, 0]
    assert np.max(np.abs(q1 - q8)) < 1e-12 * np.max(np.abs(q1))
    assert np.min(q1) > 0


@pytest.mark.parametrize("explicit", ["RampRK4", "RampRK45"])
def test_explicit_methods_and_the_implicit_method_agree(cli, tmp_path, explicit):
    other = run(cli, tmp_path, CASES, component=explicit)
    implicit = run(cli, tmp_path, CASES, component="RampImplicit")
    for member in ("Uamp=2", "Uamp=8"):
        z_other, z_imp = other[f"sv.z[{member}]"], implicit[f"sv.z[{member}]"]
        stroke = np.max(np.abs(z_other))
        assert np.max(np.abs(z_other - z_imp)) < 0.01 * stroke
        h_other, h_imp = other[f"sv.h[{member}]"], implicit[f"sv.h[{member}]"]
        assert np.max(np.abs(h_other - h_imp)) < 0.01 * np.max(np.abs(h_other))


def central_differences(f, t, x):
    x = np.asarray(x, dtype=float)
    columns = []
    for j in range(len(x)):
        h = 1e-6 * max(abs(x[j]), 1e-6)
        up, down = x.copy(), x.copy()
        up[j] += h
        down[j] -= h
        columns.append((np.array(f(t, list(up))) - np.array(f(t, list(down)))) / (2 * h))
    return np.column_stack(columns)


def test_the_jacobian_of_the_derivatives_through_the_loop_agrees_with_differences():
    # the implicit methods take d der(x)/dx from the generated code: forward mode through the
    # loop block, whose tears move with the states; for a batch, member by member
    from polesynth import load

    module = load(str(FIGS / "fig4_step.spec")).module
    assert module.HAS_JACOBIAN
    t = 0.005
    single = module.bind(module.parameters({"Uamp": 8.0}))
    x = np.array(module.initial_state(module.parameters({})), dtype=float)
    for _ in range(500):  # 1 ms away from rest: the flapper moves, the nozzle flows differ
        x = x + 2e-6 * np.array(single(t, list(x)), dtype=float)

    def dense(entries, members=()):
        matrix = np.zeros((len(x), len(x)) + members)
        for (i, j), v in entries.items():  # the entries that are not 0
            matrix[i, j] = v
        return matrix

    amplitudes = np.array([2.0, 5.0, 8.0])
    batch = module.bind(module.parameters({"Uamp": amplitudes}))
    analytic = dense(batch(t, np.tile(x[:, None], (1, 3)), "jacobian"), (3,))
    for k, amplitude in enumerate(amplitudes):
        member = module.bind(module.parameters({"Uamp": amplitude}))
        expected = central_differences(member, t, x)
        assert np.allclose(dense(member(t, list(x), "jacobian")), analytic[..., k],
                           rtol=1e-9, atol=0)
        scale = np.abs(expected).max(axis=1, keepdims=True)
        assert np.all(np.abs(analytic[..., k] - expected) <= 1e-5 * scale)


# ---- what the paper says of its figures ----------------------------------------------------------

@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    from polesynth import load

    return {name: load(str(FIGS / f"{name}.spec")).run()
            for name in ("fig4_step", "fig5_pressure", "fig6_jump", "fig7_jump_pressure")}


def test_fig4_flapper_follows_the_rise_then_takes_a_smaller_position(figures):
    r = figures["fig4_step"]
    t = r.times
    for k in range(2):
        h, U = r["sv.h"][:, k], r["sv.U"][:, k]
        rising = (t > 0.002) & (t < 0.01)
        assert np.corrcoef(h[rising], U[rising])[0, 1] > 0.95
        peak = t[np.argmax(h)]
        assert 0.008 <= peak <= 0.013
        assert h[-1] < 0.9 * np.max(h)


def test_fig4_spool_rises_to_a_new_steady_value_with_a_delay(figures):
    r = figures["fig4_step"]
    t = r.times
    for k in range(2):
        z, U = r["sv.z"][:, k], r["sv.U"][:, k]
        at = np.searchsorted(t, 0.005)
        assert z[at] / z[-1] < U[at] / U[-1]               # lags behind the input
        tail = t > 0.04
        assert np.ptp(z[tail]) < 0.03 * z[-1]               # has (nearly) settled
    assert r["sv.z"][-1, 1] / r["sv.z"][-1, 0] == pytest.approx(4, rel=0.05)


def test_fig6_fig7_after_a_jump_the_spool_returns(figures):
    for name in ("fig6_jump", "fig7_jump_pressure"):
        r = figures[name]
        for k in range(2):
            z = r["sv.z"][:, k]
            assert abs(z[-1]) < 0.1 * np.max(np.abs(z)), name


def test_fig5_fig7_higher_pressure_smaller_flapper_shift_greater_spool_stroke(figures):
    for name in ("fig5_pressure", "fig7_jump_pressure"):
        r = figures[name]
        assert r.members.labels == ["p1=7000000", "p1=21000000"]
        h, z = r["sv.h"], r["sv.z"]
        assert np.max(h[:, 1]) < np.max(h[:, 0]), name
        assert np.max(z[:, 1]) > np.max(z[:, 0]), name


# ---- errors that say what, where and when ---------------------------------------------------------

def test_negative_diameter_is_refused(cli, tmp_path):
    r = cli("run", FIGS / "fig4_step.spec", "--set", "sv.nf.dr2=-2e-4", "--out", tmp_path / "x.csv")
    assert r.code == 1
    assert "assertion failed: the diameter of a resistor must be positive" in r.err
    assert "resistor.spec:" in r.err and not (tmp_path / "x.csv").exists()


def test_a_closed_nozzle_stops_the_run(cli, tmp_path):
    # 5 kV drives the flapper (about 0.2 um at 8 V) onto a nozzle 40 um away
    r = cli("run", FIGS / "fig4_step.spec", "--set", "Uamp=5000", "--out", tmp_path / "x.csv")
    assert r.code == 1
    line, col, msg = first(r)
    assert msg.startswith("assertion failed: the flapper closes a nozzle") and "at t = 0.00" in msg
    assert "nozzle_flapper.spec" in r.err
    assert not (tmp_path / "x.csv").exists()


def test_a_gap_too_narrow_stops_the_run_with_the_models_own_message(cli, tmp_path):
    # a gap of 0.1 um: the loop's damped Newton alone does not find the start flows of the
    # nozzles; its homotopy does, and the flapper soon closes a nozzle
    r = cli("run", FIGS / "fig4_step.spec", "--set", "sv.nf.hsymm=1e-7", "--out",
            tmp_path / "x.csv")
    assert r.code == 1
    line, col, msg = first(r)
    assert msg.startswith("assertion failed: the flapper closes a nozzle") and "at t = " in msg
    assert "nozzle_flapper.spec" in r.err.splitlines()[0]
    assert not (tmp_path / "x.csv").exists()


# ---- the library elements against a hand calculation ---------------------------------------------

ELEMENTS = """
    import hydraulics;
    component Bench {
        Resistor r(d = 1e-3, lr = 1e-3);
        Nozzle n(dnoz = 4e-4, lrn = 5e-4);
        Tee t;
        Oil oil;
        goal r.p_in, r.q -> r.p_out;
        goal n.p_in, n.q, n.gap -> n.p_out;
        goal t.q1, t.q2 -> t.q_trunk;
        goal oil.p -> oil.rho, oil.nue;
    }
"""


def _oil(p):
    rho = 870 / (1 + 8e-4 * 25) * (1 + p / (12 * p + 16.4e8))
    return rho, 32e-6 * (1 + 3e-8 * p)


def test_library_elements_against_hand_calculations(cli, write):
    path = write("bench.spec", ELEMENTS)
    out = values(cli("compute", path, "--goal", "oil.p -> oil.rho, oil.nue", "--set",
                     "oil.p=2e7").out)
    rho, nue = _oil(2e7)
    assert out["oil.rho"] == pytest.approx(rho) and out["oil.nue"] == pytest.approx(nue)

    p_in, q = 2e7, 1e-5
    rho, nue = _oil(p_in)
    area = math.pi * 1e-3**2 / 4
    drop = 75 * 1e-3 * nue * rho * math.pi / area**2 / 8 * q + rho / 2 / (0.7 * area)**2 * q * q
    out = values(cli("compute", path, "--goal", "r.p_in, r.q -> r.p_out", "--set", f"r.p_in={p_in}",
                     "--set", f"r.q={q}").out)
    assert out["r.p_out"] == pytest.approx(p_in - drop, rel=1e-12)

    p_in, q, gap = 1e7, 4e-6, 4e-5
    rho, nue = _oil(p_in)
    ac = math.pi * 4e-4 * gap
    drop = 75 * 5e-4 * nue * rho * math.pi / ac**2 / 8 * q + rho / 2 / (0.65 * ac)**2 * q * q
    out = values(cli("compute", path, "--goal", "n.p_in, n.q, n.gap -> n.p_out", "--set",
                     f"n.p_in={p_in}", "--set", f"n.q={q}", "--set", f"n.gap={gap}").out)
    assert out["n.p_out"] == pytest.approx(p_in - drop, rel=1e-12)

    out = values(cli("compute", path, "--goal", "t.q1, t.q2 -> t.q_trunk", "--set", "t.q1=2e-6",
                     "--set", "t.q2=3e-6").out)
    assert out["t.q_trunk"] == pytest.approx(5e-6)


def test_the_plan_of_fig4_shows_the_loop_and_its_tears(cli):
    r = cli("plan", FIGS / "fig4_step.spec")
    assert r.code == 0
    assert "1 loop block" in r.out
    for tear in ("sv.nf.h", "sv.nf.N1.q", "sv.nf.N2.q", "sv.nf.IE4.p"):
        assert f"iterate  {tear}" in r.out


def test_the_spool_rests_on_its_end_stop(cli, tmp_path):
    out = tmp_path / "stop.npz"
    r = cli("run", ROOT / "specs" / "servovalve" / "end_stop.spec", "--out", out)
    assert r.code == 0, r.err
    data = np.load(out)
    z = data["sv.z"]
    zmax = 6.8e-4
    assert np.max(z[:, 0]) <= zmax * (1 + 1e-6)  # never through the stop
    assert z[-1, 0] == pytest.approx(zmax, rel=1e-6)  # and resting on it
    assert np.max(z[:, 1]) > 1.3 * zmax  # without a stop it travels on
    hits = data["events_time"][(data["events_member"] == 0)
                               & np.char.startswith(data["events_what"], "when")]
    assert len(hits) == 1 and 0.009 < hits[0] < 0.0095


def test_the_datasheet_servovalve_fitted_to_the_papers(cli, tmp_path):
    # docs/servovalve.md: the rated flow and the -90 deg frequency of the datasheet valve,
    # fitted to a step of the paper's physical valve in the same circuit
    paper = tmp_path / "paper.csv"
    r = cli("run", SPECS / "servovalve" / "flow_step.spec", "--out", paper)
    assert r.code == 0 and "on the Python backend" not in r.err, r.err
    header, data = read_csv(paper)
    steady_flow = data[-1, header.index("q")]
    r = cli("fit", SPECS / "servovalve" / "datasheet_step.spec", "--data", paper, "--param",
            "Q_r=1e-3:1e-4:1e-2", "--param", "f90=100:10:1000", "--param", "D=0.7:0.1:2")
    assert r.code == 0, r.err
    fitted = {m[1]: float(m[2]) for m in re.finditer(r"^  (\w+)\s+= (\S+)", r.out, re.M)}
    # the valve's flow is linear in its current: at 0.05 A, the flow at 0.04 A over 0.8
    assert fitted["Q_r"] == pytest.approx(steady_flow / 0.8, rel=0.01)
    # the paper's valve lags 90 deg at 145.9 Hz under a +-8 V sine (docs/servovalve.md)
    assert fitted["f90"] == pytest.approx(145.9, rel=0.1)
