"""FMI 2.0 export through the command line, checked with FMPy as the importer: the FMU
validates, simulates (Model Exchange with FMPy's CVode, and Co-Simulation with its own solver)
as `polesynth run` does, takes parameters and inputs, and the errors say where and why."""

from __future__ import annotations

import shutil
import zipfile

import numpy as np
import pytest

from conftest import SPECS

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                                reason="no C compiler to build the FMU's binary")

FIG4 = SPECS / "servovalve" / "fig4_step.spec"


@pytest.fixture(scope="module")
def fig4_fmu(tmp_path_factory):
    from polesynth.cli import main

    path = tmp_path_factory.mktemp("fmu") / "fig4.fmu"
    assert main(["export", str(FIG4), "--fmi", "2.0", "-o", str(path)]) == 0
    return path


def polesynth_run(spec, **values):
    import polesynth as ps

    return ps.load(spec).run(values)


def test_the_fmu_validates_and_holds_sources_and_binary(fig4_fmu):
    assert validate_fmu(str(fig4_fmu)) == []
    names = zipfile.ZipFile(fig4_fmu).namelist()
    assert {"modelDescription.xml", "sources/fmi2.c", "sources/model.c",
            "binaries/linux64/Fig4.so"} <= set(names)
    description = fmpy.read_model_description(str(fig4_fmu))
    variables = {v.name: v for v in description.modelVariables}
    uamp = variables["Uamp"]
    assert (uamp.causality, uamp.variability, uamp.start, uamp.unit) == (
        "parameter", "tunable", "2.0", "V")
    assert uamp.description == "amplitude of the input voltage"
    assert variables["sv.p1"].causality == "parameter"
    assert (variables["sv.sp.E"].causality, variables["sv.sp.E"].start) == ("parameter",
                                                                               "210000000000.0")
    assert variables["sv.z"].causality == "output"
    assert variables["der(sv.sp.z)"].derivative is variables["sv.sp.z"]
    assert description.modelExchange and description.coSimulation


@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
def test_fig4_at_8_volts_as_polesynth_runs_it(fig4_fmu, kind):
    ours = polesynth_run(FIG4, Uamp=8)
    z = ours["sv.z"][:, 0]
    result = fmpy.simulate_fmu(str(fig4_fmu), fmi_type=kind, output=["sv.z"],
                               start_values={"Uamp": 8}, output_interval=1e-4,
                               relative_tolerance=1e-6)
    theirs = np.interp(ours.times, result["time"], result["sv.z"])
    assert np.max(np.abs(theirs - z)) < 1e-4 * np.max(np.abs(z))


@pytest.mark.parametrize("values", [
    {"sv.p1": 7e6},  # the supply pressure of Fig. 5
    {"sv.E": 1.5e11},  # the parts' moduli follow the valve's, as on `--set`
    {"sv.E": 1.5e11, "sv.sp.E": 2.1e11},  # until the importer sets one of them
])
def test_a_parameter_set_through_fmpy_acts_as_in_polesynth(fig4_fmu, values):
    ours = polesynth_run(FIG4, Uamp=8, **values)
    result = fmpy.simulate_fmu(str(fig4_fmu), fmi_type="CoSimulation", output=["sv.z"],
                               start_values={"Uamp": 8, **values}, output_interval=1e-4,
                               relative_tolerance=1e-6)
    z = ours["sv.z"][:, 0]
    theirs = np.interp(ours.times, result["time"], result["sv.z"])
    assert np.max(np.abs(theirs - z)) < 1e-4 * np.max(np.abs(z))
    assert abs(z[-1] - polesynth_run(FIG4, Uamp=8)["sv.z"][-1, 0]) > 0.01 * abs(z[-1])


MSL = ["First", "Oscillator", "CauerLowPassAnalog", "Rectifier", "Filter",
       "ControlledTemperature", "DCPM_Start"]


@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
@pytest.mark.parametrize("name", MSL)
def test_an_msl_example_in_fmpy_matches_its_polesynth_run(cli, tmp_path, name, kind):
    spec = SPECS / "msl" / f"{name}.spec"
    path = tmp_path / f"{name}.fmu"
    r = cli("export", spec, "--fmi", "2.0", "-o", path)
    assert r.code == 0, r.err
    assert validate_fmu(str(path)) == []
    ours = polesynth_run(spec)
    interval = float(ours.times[1] - ours.times[0])
    result = fmpy.simulate_fmu(str(path), fmi_type=kind, output=list(ours.series),
                               output_interval=interval, relative_tolerance=1e-7)
    for column, values in ours.series.items():  # the tube test of shared/msl/README.md
        reference = values[:, 0]
        tube = np.maximum(1e-3 * np.max(np.abs(reference)), 2e-3 * np.abs(reference))
        off = np.abs(np.interp(ours.times, result["time"], result[column]) - reference)
        if len(np.unique(reference)) <= 2:  # a discrete signal: its jumps within a sample
            for shift in (-interval, interval):
                off = np.minimum(off, np.abs(np.interp(ours.times + shift, result["time"],
                                                       result[column]) - reference))
        assert np.all(off <= tube), (column, float(np.max(off / tube)))


def test_an_input_the_component_leaves_open(cli, write, tmp_path):
    path = write("lag.spec", """
    /// A first-order lag, its input u left open.
    component Lag {
        param tau = 0.05 [s] "time constant";
        param K = 2;
        var u [V] "input", y [V] "output";
        tau*der(y) = K*u - y;
    }
    """)
    fmu = tmp_path / "lag.fmu"
    r = cli("export", path, "--fmi", "2.0", "-o", fmu)
    assert r.code == 0, r.err
    assert "1 inputs" in r.out
    description = fmpy.read_model_description(str(fmu))
    u = next(v for v in description.modelVariables if v.name == "u")
    assert u.causality == "input"
    signal = np.array([(0.0, 1.5), (1.0, 1.5)], dtype=[("time", float), ("u", float)])
    for kind in ("ModelExchange", "CoSimulation"):
        result = fmpy.simulate_fmu(str(fmu), fmi_type=kind, input=signal, output=["y"],
                                   stop_time=0.2, output_interval=0.01,
                                   relative_tolerance=1e-8)
        exact = 2 * 1.5 * (1 - np.exp(-result["time"] / 0.05))
        assert np.allclose(result["y"], exact, rtol=1e-4, atol=1e-6), kind


def test_a_relation_of_parameters_alone_in_a_default_and_an_init(cli, write, tmp_path):
    # an `if` of parameters in a default that follows others and in an init: the FMU takes
    # the branch its parameters give (it once read the relation as an event's mode before
    # the start had captured any: always the else branch), also after the importer sets them
    path = write("fill.spec", """
    component Fill {
        param p0 = 4e6;
        param p_start = 8e6;
        param V_start = (if p_start > p0 then 1 else 2);
        var V, W;
        der(V) = -1;
        der(W) = 0;
        init V = V_start;
        init W = if p0 > 1e6 then 10 else 20;
        simulate { stop = 1; output = 0.5; record = (V, W); }
    }
    """)
    fmu = tmp_path / "fill.fmu"
    assert cli("export", path, "--fmi", "2.0", "-o", fmu).code == 0
    for kind in ("ModelExchange", "CoSimulation"):
        for values, v0, w0 in (({}, 1, 10), ({"p_start": 1e6}, 2, 10), ({"p0": 1e5}, 1, 20)):
            result = fmpy.simulate_fmu(str(fmu), fmi_type=kind, start_values=values,
                                       output=["V", "W"], output_interval=0.5)
            assert np.allclose(result["V"], v0 - result["time"], atol=1e-9), (kind, values)
            assert np.allclose(result["W"], w0), (kind, values)


def test_without_a_compiler_the_export_fails_unless_the_sources_are_asked(cli, tmp_path,
                                                                          monkeypatch):
    # never an FMU without its binary and exit 0, unless --source-only asks for the sources
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.delenv("CC", raising=False)
    path = tmp_path / "decay.fmu"
    r = cli("export", SPECS / "examples" / "decay.spec", "--fmi", "2.0", "-o", path)
    assert r.code == 1 and "no C compiler found" in r.err and "--source-only" in r.err
    assert not path.exists()
    for version, interface in (("2.0", "fmi2"), ("3.0", "fmi3")):
        r = cli("export", SPECS / "examples" / "decay.spec", "--fmi", version, "-o", path,
                "--source-only")
        assert r.code == 0 and "the C sources only" in r.out, r.err
        names = zipfile.ZipFile(path).namelist()
        assert f"sources/{interface}.c" in names and "sources/core.c" not in names
        assert not any(n.startswith("binaries/") for n in names)
    assert "sources/buildDescription.xml" in names


def test_a_host_function_cannot_be_exported(cli, write, tmp_path):
    write("hosts.py", "def double(v):\n    return 2*v\n")
    path = write("h.spec", """
    component H {
        var x, y;
        x -> y {hosts.double};
        der(x) = -y;
        init x = 1;
        simulate { stop = 1; }
    }
    """)
    r = cli("export", path, "--fmi", "2.0", "-o", tmp_path / "h.fmu")
    assert r.code == 1
    assert ":3:5: error: this relation calls the host function `hosts.double`" in r.err
    assert not (tmp_path / "h.fmu").exists()


def test_bad_export_arguments(cli, tmp_path):
    r = cli("export", SPECS / "examples" / "decay.spec", "--fmi", "2.0", "-o", tmp_path / "x.zip")
    assert r.code == 1 and "an FMU's file ends in .fmu" in r.err
    r = cli("export", SPECS / "examples" / "decay.spec", "--fmi", "1.0", "-o", tmp_path / "x.fmu")
    assert r.code == 2


@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
def test_a_sampled_controller_as_polesynth_runs_it(cli, write, tmp_path, kind):
    """`sample(t0, dt)` instants are time events of the FMU."""
    path = write("s.spec", """
    component Sampled {
        param Kp = 2;
        discrete u = 0;
        var y;
        der(y) = u;
        when sample(0, 0.1) { u := Kp*(1 - y); }
        simulate { stop = 0.5; output = 0.05; rtol = 1e-10; atol = 1e-12; record = (y, u); }
    }
    """)
    r = cli("export", path, "--fmi", "2.0", "-o", tmp_path / "s.fmu")
    assert r.code == 0, r.err
    ours = polesynth_run(path)
    result = fmpy.simulate_fmu(str(tmp_path / "s.fmu"), fmi_type=kind, output=["y"],
                               output_interval=0.05, relative_tolerance=1e-10)
    assert np.allclose(np.interp(ours.times, result["time"], result["y"]), ours["y"][:, 0],
                       atol=1e-8)


def test_a_discrete_variable_is_declared_discrete_not_a_state(cli, write, tmp_path):
    path = write("ball.spec", """
    /// A ball that counts its bounces.
    component Ball {
        param r = 0.8;
        discrete bounces = 0;
        var h [m], v [m/s];
        init h = 1;
        der(h) = v;
        der(v) = -9.81;
        when h <= 0 and v < 0 { reinit(v, -r*v); bounces := bounces + 1; }
        simulate { stop = 2; record = (h, bounces); }
    }
    """)
    fmu = tmp_path / "ball.fmu"
    r = cli("export", path, "--fmi", "2.0", "-o", fmu)
    assert r.code == 0, r.err
    description = fmpy.read_model_description(str(fmu))
    by_name = {v.name: v for v in description.modelVariables}
    assert by_name["bounces"].variability == "discrete"
    assert "der(bounces)" not in by_name
    assert len(description.derivatives) == 2  # h and v, the continuous states
    if any(n.startswith("binaries/") for n in zipfile.ZipFile(fmu).namelist()):
        result = fmpy.simulate_fmu(str(fmu), fmi_type="ModelExchange", stop_time=1.5,
                                   output=["bounces"], relative_tolerance=1e-8)
        # the first bounce at sqrt(2/g) = 0.4515 s, the second 0.8*2*0.4515 s later
        assert result["bounces"][-1] == 2


def in_tube(ours, result, columns):
    """How far each column of an FMPy result is off `polesynth run`'s, in tubes of
    shared/msl/README.md (at most 1 agrees)."""
    used = {}
    for column in columns:
        reference = ours[column][:, 0]
        tube = np.maximum(1e-3 * np.max(np.abs(reference)), 2e-3 * np.abs(reference))
        off = np.abs(np.interp(ours.times, result["time"], result[column]) - reference)
        used[column] = float(np.max(off / tube))
    return used


def test_co_simulation_keeps_a_stiff_line_on_its_quasi_steady_pressure(cli, tmp_path):
    # the 0.1 l line between pump, relief valve and check valve is a stiff state (7 us) that
    # follows the accumulator's slow charging: the FMU's stiffly accurate solver ends its
    # steps on the line's quasi-steady pressure (ROS2 ended them up to 30 Pa off it, and the
    # check valve's flow 1.75 tubes off at t = 5.86 s)
    spec = SPECS / "examples" / "pump_accumulator.spec"
    fmu = tmp_path / "pump.fmu"
    r = cli("export", spec, "--fmi", "2.0", "-o", fmu)
    assert r.code == 0, r.err
    ours = polesynth_run(spec)
    result = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation",
                               output=["check.q", "line.p", "accumulator.p"],
                               output_interval=0.01)
    used = in_tube(ours, result, ["check.q", "line.p", "accumulator.p"])
    assert max(used.values()) < 0.5, used


def test_co_simulation_factors_the_iteration_matrix_by_its_sparsity(cli, write, tmp_path):
    # a ring of 40 stages around a hub that feeds each of them and follows their mean: the
    # solver's LU keeps to the Jacobian's pattern, in an order that eliminates the hub late
    # (first, it would fill the whole matrix)
    path = write("ring.spec", """
    /// A ring of first-order stages around a hub that feeds each and follows their mean.
    component Ring {
        const N = 40;
        param tau = 1e-3 [s];
        var hub, x[N];
        der(hub) = (1 - hub)/tau + (sum(x[k] for k in 1:N)/N - hub)/(5*tau);
        der(x[1]) = (x[N] - x[1])/tau + (hub - x[1])/(3*tau);
        for k in 2:N { der(x[k]) = (x[k - 1] - x[k])/tau + (hub - x[k])/(3*tau); }
        simulate { stop = 2e-2; output = 1e-4; record = (hub, x[1], x[20], x[40]); }
    }
    """)
    fmu = tmp_path / "ring.fmu"
    r = cli("export", path, "--fmi", "2.0", "-o", fmu)
    assert r.code == 0, r.err
    source = zipfile.ZipFile(fmu).read("sources/fmi2.c").decode()
    factors = int(source.split("#define NLU ")[1].split()[0])
    assert 161 < factors < 41 * 41 / 4  # df/dx's 161 nonzeros and their fill, not dense
    ours = polesynth_run(path)
    result = fmpy.simulate_fmu(str(fmu), fmi_type="CoSimulation", output=list(ours.series),
                               output_interval=1e-4, relative_tolerance=1e-8)
    used = in_tube(ours, result, list(ours.series))
    assert max(used.values()) < 0.05, used
