"""Arrays kept whole: a large regular `for` nest stays one array equation through the plan and
the code, and gives what the same model unrolled gives, and the closed forms."""

from __future__ import annotations

import json
import math
import re
import sys

import numpy as np
import pytest

from conftest import ROOT, read_csv, tanks_spec

sys.path.insert(0, str(ROOT / "benchmarks"))

from heat_spec import heat_block_spec, pipeline_spec  # noqa: E402

CHAIN = """
    /// A chain of first-order stages: x[k] is the chance of k events of a Poisson process.
    component Chain {
        const N = 1000;
        param tau = 1e-3 [s];
        var x[N], last;
        der(x[1]) = (1 - x[1])/tau;
        for k in 2:N { der(x[k]) = (x[k - 1] - x[k])/tau; }
        last = x[N];
        init x = 0;
        simulate { stop = 5e-3; method = bdf; rtol = 1e-8; atol = 1e-12; output = 1e-3;
                   record = (x[1], x[3], x[8], last); }
    }
"""


def poisson_tail(k: int, m: np.ndarray) -> np.ndarray:
    """P(at least k events) of a Poisson process of mean m."""
    return 1 - np.exp(-m) * sum(m ** j / math.factorial(j) for j in range(k))


def columns(header_data):
    header, data = header_data
    return {name: data[:, k] for k, name in enumerate(header)}


def results(cli, path, *more):
    out = path.parent / f"{path.stem}{''.join(more).replace('-', '_')}.csv"
    result = cli("run", path, "--out", out, *more)
    assert result.code == 0, result.err
    return columns(read_csv(out)), result


def test_a_chain_is_one_array_step_in_the_plan(cli, write):
    path = write("chain.spec", CHAIN)
    plan = cli("plan", path)
    assert plan.code == 0, plan.err
    assert "1000 states (x[1:1000])" in plan.out
    assert "der(x[2:1000]) := (x[1:999] - x[2:1000])/tau" in plan.out
    assert "(999 elements)" in plan.out
    steps = json.loads(cli("plan", path, "--format", "json").out)["steps"]
    assert [s["kind"] for s in steps].count("array") == 1
    assert next(s for s in steps if s["kind"] == "array")["elements"] == 999


@pytest.mark.parametrize("backend", ["native", "python"])
def test_a_chain_kept_whole_meets_its_closed_form_and_its_unrolled_self(cli, write, backend):
    path = write("chain.spec", CHAIN)
    kept, _ = results(cli, path, "--backend", backend)
    unrolled, _ = results(cli, path, "--backend", backend, "--unroll")
    m = kept["time"] / 1e-3
    for k in (1, 3, 8):
        assert np.allclose(kept[f"x[{k}]"], poisson_tail(k, m), atol=1e-6)
        assert np.allclose(kept[f"x[{k}]"], unrolled[f"x[{k}]"], atol=1e-7)
    assert np.allclose(kept["last"], 0, atol=1e-12)  # the 1000th stage has not stirred yet


def heat_exact(x, t, L=0.1, conductivity=200, rho_c=2.4e6, q=1e5, T0=293.15):
    """The block's temperature, uniform over y and z: the separable series of the 1-D heat
    equation with u(0) = T0 and the flux q into x = L."""
    alpha = conductivity / rho_c
    b = (2 * np.arange(400) + 1) * np.pi / (2 * L)
    series = ((-1.0) ** np.arange(400) * np.sin(b * x) / b ** 2 * np.exp(-alpha * b ** 2 * t))
    return T0 + q * x / conductivity - 2 * q / (conductivity * L) * series.sum()


@pytest.mark.parametrize("backend", ["native", "python"])
def test_a_heat_block_meets_the_separable_solution(cli, tmp_path, backend):
    n = 10
    path = tmp_path / "heat.spec"
    path.write_text(heat_block_spec(n).replace("record = (T[1], T[N*N*N])",
                                               "record = (T[1], T[555], T[N*N*N])"))
    plan = cli("plan", path)
    assert "1000 states (T[1:1000])" in plan.out and "10 steps" in plan.out
    got, _ = results(cli, path, "--backend", backend)
    h = 0.1 / n
    for name, x in (("T[1]", h / 2), ("T[555]", 5.5 * h), ("T[1000]", 0.1 - h / 2)):
        for t, value in zip(got["time"][3::3], got[name][3::3]):
            # a finite volume of 10 cells: off by O(h^2), 0.014 K of a 44 K rise at x = L
            assert value == pytest.approx(heat_exact(x, t), abs=0.03), (name, t)


def test_the_code_of_an_array_equation_does_not_grow_with_its_elements(cli, tmp_path):
    sizes = []
    for n in (10, 40):
        path = tmp_path / f"heat{n}.spec"
        path.write_text(heat_block_spec(n))
        module = tmp_path / f"heat{n}.py"
        assert cli("compile", path, "-o", module).code == 0
        sizes.append(len(module.read_text()))
    assert abs(sizes[1] - sizes[0]) < 200  # the digits of the boxes, no line an element


def test_a_pipeline_kept_whole_holds_what_is_pumped_into_it(cli, write):
    path = write("line.spec", pipeline_spec(120, "stop = 1e-3; method = bdf; rtol = 1e-8; "
                                             "output = 1e-4; record = (pipe.p, pipe.q_b);"))
    plan = cli("plan", path).out
    assert "der(pipe.p[2:120]) := (pipe.q[1:119] - pipe.q[2:120])/pipe.C" in plan
    kept, _ = results(cli, path)
    unrolled, _ = results(cli, path, "--unroll")
    pressures = np.array([kept[f"pipe.p[{k}]"] for k in range(1, 121)])
    assert np.allclose(pressures, [unrolled[f"pipe.p[{k}]"] for k in range(1, 121)], rtol=1e-9)
    # the wave has not reached the tank (2 m at 1281 m/s): the line holds all that was pumped
    capacitance = 2 / 120 * np.pi * 0.004 ** 2 / 4 / 1.4e9
    stored = capacitance * (pressures - 1e5).sum(axis=0)
    assert stored == pytest.approx(2e-5 * kept["time"], rel=1e-6, abs=1e-15)
    assert np.abs(kept["pipe.q_b"]).max() < 1e-20


def test_a_model_the_array_form_cannot_plan_is_unrolled_and_says_why(cli, write):
    # a pressure source fixes the first segment's pressure, a state: index reduction, which
    # sees the elements one by one
    path = write("fixed.spec", """
        import hydraulics;

        /// A line between two pressures.
        component Fixed {
            hydraulics.PressureSource inlet(p0 = 2e5);
            hydraulics.Tank tank(p0 = 1e5);
            hydraulics.Pipeline pipe(N = 120, L = 2, d = 0.004, p_start = 2e5);
            connect(inlet.port, pipe.a);
            connect(pipe.b, tank.port);
            simulate { stop = 5e-4; method = bdf; output = 1e-4; record = (pipe.p[60], pipe.q_b); }
        }
    """)
    plan = cli("plan", path)
    assert plan.code == 0
    assert "the arrays are unrolled, one equation an element" in plan.err
    assert "elements)" not in plan.out  # no array step
    got, result = results(cli, path)
    assert "the arrays are unrolled" in result.err
    # the tank's pressure travels up the line from its end: not yet half way at 0.5 ms
    assert np.allclose(got["pipe.p[60]"], 2e5, rtol=1e-6)
    assert got["pipe.q_b"][-1] < 0  # out of its end into the tank


def test_an_index_out_of_range_in_a_large_loop_is_an_error_at_its_place(cli, write):
    path = write("bad.spec", """
        component Bad {
            const N = 500;
            var x[N];
            for k in 1:N { der(x[k]) = -x[k + 1]; }
            simulate { stop = 1; }
        }
    """)
    result = cli("check", path)
    assert result.code == 1
    assert "bad.spec:4:35: error: index 501 is out of range: `x` has indices 1 to 500 " \
           "(at k = 500)" in result.err


def test_check_counts_the_elements_of_an_array_kept_whole(cli, write):
    result = cli("check", write("chain.spec", CHAIN))
    assert result.code == 0
    assert "Chain: 1001 equations, 1001 unknowns (1000 states, 1 algebraic, 0 discrete)" \
        in result.out
    assert json.loads(cli("plan", write("chain.spec", CHAIN), "--format", "json").out)[
        "balance"] is None  # counted one by one by `check`


def test_an_array_model_with_scalar_states_and_an_event_traces_whole_on_the_native_backend(
        cli, write):
    # the scalars and the discrete state read one by one, the array a part at a time
    path = write("switched.spec", """
        component Switched {
            const N = 1000;
            param tau = 1e-3 [s];
            var x[N], y;
            discrete u = 0;
            der(y) = -y/tau;
            der(x[1]) = (u - x[1])/tau;
            for k in 2:N { der(x[k]) = (x[k - 1] - x[k])/tau; }
            when y < 0.2 { u := 1; }
            init x = 0; init y = 1;
            simulate { stop = 5e-3; method = bdf; output = 1e-3; record = (x[1], x[3], u); }
        }
    """)
    kept, run = results(cli, path, "--backend", "native")
    assert "on the Python backend" not in run.err
    unrolled, _ = results(cli, path, "--backend", "native", "--unroll")
    switched = math.log(5) * 1e-3  # y = exp(-t/tau) reaches 0.2
    late = kept["time"] > switched
    assert np.all(kept["u"][late] == 1) and np.all(kept["u"][~late] == 0)
    for name in ("x[1]", "x[3]"):
        assert np.allclose(kept[name], unrolled[name], atol=1e-6)
    first = 1 - np.exp(-(kept["time"][late] - switched) / 1e-3)
    assert np.allclose(kept["x[1]"][late], first, atol=1e-4)


def test_a_pipeline_kept_whole_settles_to_the_hagen_poiseuille_drop(cli, write):
    path = write("steady_line.spec", pipeline_spec(100, "stop = 0.6; method = bdf; rtol = 1e-5; "
                                                    "output = 0.1; record = (pipe.p_a, pipe.q_b);"))
    got, _ = results(cli, path, "--backend", "native")
    # laminar flow through the whole length, 128 eta L Q/(pi d^4) with eta = rho nu; the
    # line's ringing dies away at R/(2 I) = 16 nu/d^2 = 32/s
    drop = 128 * 853 * 32e-6 * 2 * 2e-5 / (math.pi * 0.004 ** 4)
    assert got["pipe.p_a"][-1] - 1e5 == pytest.approx(drop, rel=2e-5)
    assert got["pipe.q_b"][-1] == pytest.approx(-2e-5, rel=1e-5)


def test_the_python_backend_takes_the_pattern_of_an_array_models_jacobian(cli, tmp_path,
                                                                        monkeypatch):
    # a dense Jacobian of the 1,000 cells (8 MB) is past this limit: BDF runs on the pattern
    monkeypatch.setenv("POLESYNTH_MAX_DENSE_JACOBIAN_BYTES", "1000000")
    path = tmp_path / "heat.spec"
    path.write_text(heat_block_spec(10))
    got, _ = results(cli, path, "--backend", "python")
    assert got["T[1000]"][-1] == pytest.approx(heat_exact(0.1 - 0.005, 120.0), abs=0.03)
    lsoda = tmp_path / "heat_lsoda.spec"
    lsoda.write_text(heat_block_spec(10, method="lsoda"))
    refused = cli("run", lsoda, "--backend", "python")
    assert refused.code == 1
    assert "heat_lsoda.spec:40:" in refused.err
    assert "`method = lsoda` on the Python backend would take a dense Jacobian of 1,000" in \
        refused.err
    assert "POLESYNTH_MAX_DENSE_JACOBIAN_BYTES" in refused.err and "Traceback" not in refused.err


@pytest.mark.parametrize("backend", ["native", "python"])
def test_a_steady_start_of_arrays_kept_whole_is_the_linear_profile(cli, tmp_path, monkeypatch,
                                                                   backend):
    # Newton on the Jacobian's pattern: a dense one of the 1,000 cells is past this limit
    monkeypatch.setenv("POLESYNTH_MAX_DENSE_JACOBIAN_BYTES", "1000000")
    path = tmp_path / "steady.spec"
    path.write_text(heat_block_spec(10).replace("simulate {", "simulate { init = steady;"))
    got, _ = results(cli, path, "--backend", backend)
    h = 0.1 / 10
    for name, x in (("T[1]", h / 2), ("T[1000]", 0.1 - h / 2)):
        # the finite volumes' steady state is the exact one, linear in x
        assert np.allclose(got[name], 293.15 + 1e5 * x / 200, rtol=1e-9), name


@pytest.mark.parametrize("method", ["bdf", "rk4; step = 1e-5"])
def test_an_array_model_with_a_loop_block_gives_the_same_on_both_backends(cli, write, method):
    # the loop's tear an algebraic variable of IDAS (bdf), or Newton at every stage (rk4)
    path = write("looped.spec", f"""
        component Looped {{
            const N = 1000;
            param tau = 1e-3 [s];
            var x[N], a, b;
            a = b + x[N];
            b = 1 - a^3;
            der(x[1]) = (a - x[1])/tau;
            for k in 2:N {{ der(x[k]) = (x[k - 1] - x[k])/tau; }}
            init x = 0;
            simulate {{ stop = 5e-3; method = {method}; output = 1e-3;
                       record = (x[1], x[3], a, b); }}
        }}
    """)
    native, run = results(cli, path, "--backend", "native")
    assert "on the Python backend" not in run.err
    python, _ = results(cli, path, "--backend", "python")
    for name in ("x[1]", "x[3]", "a", "b"):
        assert np.allclose(native[name], python[name], atol=2e-6), name
    a = python["a"]  # a + a^3 = 1 while x[N] is 0
    assert np.allclose(a + a ** 3, 1, atol=1e-9)


def test_events_that_read_and_reinit_elements_of_an_array_kept_whole(cli, write):
    # x[1] rises to 1/2 and is set back to 0, again and again: a sawtooth of period tau ln 2
    path = write("sawtooth.spec", """
        component Sawtooth {
            const N = 200;
            param tau = 1e-3 [s];
            var x[N] [m] "the levels";
            var y, z;
            discrete Integer n = 0;
            discrete Boolean on = false;
            der(x[1]) = (1 - x[1])/tau;
            for k in 2:N { der(x[k]) = (x[k - 1] - x[k])/tau; }
            when x[1] > 0.5 { reinit(x[1], 0); n := pre(n) + 1; }
            y = if x[3] > 0.1 then 1 else 0;
            der(z) = y;
            on = x[2] > 0.2;
            init x = 0;
            simulate { stop = 5e-3; method = bdf; output = 1e-4;
                       record = (x[1], x[3], n, z, on); }
        }
    """)
    plan = cli("plan", path)
    assert "(199 elements)" in plan.out and "unrolled" not in plan.err  # kept whole
    kept, run = results(cli, path, "--backend", "native")
    assert "on the Python backend" not in run.err and "unrolled" not in run.err
    assert re.search(r"x\[3\] = \S+ m\n", run.out)  # an element has its array's unit
    period = 1e-3 * math.log(2)
    cycles = np.floor(kept["time"] / period + 1e-9)
    assert np.array_equal(kept["n"], cycles)
    away = np.abs(kept["time"] - np.round(kept["time"] / period) * period) > 1e-6
    since = kept["time"] - cycles * period
    assert np.allclose(kept["x[1]"][away], (1 - np.exp(-since / 1e-3))[away], atol=1e-4)
    for more in (("--backend", "native", "--unroll"), ("--backend", "python")):
        other, _ = results(cli, path, *more)
        assert np.array_equal(other["n"], kept["n"]), more
        for name in ("x[3]", "z", "on"):
            assert np.allclose(other[name], kept[name], atol=1e-5), (more, name)
    assert kept["on"][-1] == 1 and 0 < kept["z"][-1] < 5e-3


def test_a_parameter_array_in_an_array_equation_stays_whole(cli, write):
    path = write("tanks.spec", tanks_spec(150, "sweep A[3] = [1, 8]; stop = 5; method = bdf; "
                                          "output = 0.05; record = (h[3], h[4], q[N + 1]);"))
    plan = cli("plan", path)
    assert "der(h[1:150]) := (q[1:150] - q[2:151])/A[1:150]" in plan.out
    assert "unrolled" not in plan.err
    kept, run = results(cli, path, "--backend", "native")
    assert "on the Python backend" not in run.err and "unrolled" not in run.err
    whole = cli("run", path, "--set", "A=3")
    assert whole.code != 0 and "`A` is an array of 150 parameters" in whole.err
    small, large = (kept[f"h[3][A[3]={a}]"] for a in (1, 8))
    # the larger tank rises more slowly from the level the tanks start at
    assert np.all(small[1:] > large[1:]) and np.all(large[1:] > 1)
    for more in (("--backend", "native", "--unroll"), ("--backend", "python")):
        other, _ = results(cli, path, *more)
        for name in kept:
            assert np.allclose(other[name], kept[name], rtol=0, atol=2e-5), (more, name)


def test_record_flag_takes_elements_of_arrays_kept_whole(cli, write):
    path = write("chain.spec", CHAIN)
    kept, run = results(cli, path, "--record", "der(x[5]),x[7],x")
    assert "unrolled" not in run.err
    unrolled, _ = results(cli, path, "--record", "der(x[5]),x[7],x", "--unroll")
    assert set(kept) == {"time", "der(x[5])"} | {f"x[{k}]" for k in range(1, 1001)}
    for name in ("der(x[5])", "x[7]", "x[1000]"):
        assert np.allclose(kept[name], unrolled[name], rtol=1e-6, atol=1e-9), name
    t = kept["time"][1:] / 1e-3  # x[k]: the chance of k or more events by t/tau
    assert np.allclose(kept["x[7]"][1:], poisson_tail(7, t), atol=1e-6)
    bad = cli("run", path, "--record", "x[1001]")
    assert bad.code != 0 and "no variable named `x[1001]`" in bad.err
    assert "internal error" not in bad.err


def test_the_values_a_run_keeps_have_a_limit_that_the_message_names(cli, write, monkeypatch):
    # every state is kept at every output point: 1,000 states at 5,001 points are 5 million
    path = write("chain.spec", CHAIN.replace("output = 1e-3;", "output = 1e-6;"))
    monkeypatch.setenv("POLESYNTH_MAX_OUTPUT_VALUES", "1000000")
    refused = cli("run", path)
    assert refused.code != 0 and "internal error" not in refused.err
    assert "chain.spec:10:70: error: `output` = 1e-06 gives 5,001 output points of 1,000 states" \
        in refused.err
    assert "POLESYNTH_MAX_OUTPUT_VALUES" in refused.err
    flagged = cli("run", write("plain.spec", CHAIN), "--output", "1e-6")
    assert flagged.code != 0 and "--output 1e-06: " in flagged.err
    monkeypatch.setenv("POLESYNTH_MAX_OUTPUT_VALUES", "10000000")
    assert cli("run", path, "--out", path.with_suffix(".csv")).code == 0
