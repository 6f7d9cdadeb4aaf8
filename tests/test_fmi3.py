"""FMI 3.0 export, and what FMI 2.0 and 3.0 share: directional derivatives, FMU states, the
calling sequence of the standard (Initialization Mode, terminate in Co-Simulation), and an
export that either writes an FMU that loads and runs or refuses with a clear error."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
import sys
import zipfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from conftest import fmpy_simulate_logged, read_csv, tanks_spec

fmpy = pytest.importorskip("fmpy")
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Model, FMU2Slave  # noqa: E402
from fmpy.fmi3 import FMU3Model, FMU3Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                                reason="the FMU's binary needs a C compiler")

# an input, a loop block (w + 0.1 w^3 = u, torn) and a state: the directional derivatives go
# through the block
LOOP = """
/// A lag driven through a cubic loop.
component Loop {
    param tau = 0.05 [s] "time constant";
    param K = 2 "gain";
    param k2 = 2*K "a parameter that follows K";
    var u "input", y "output", w, q;
    w + 0.1*w^3 = u;
    q = w*y + k2;
    tau*der(y) = K*w - y;
    simulate { stop = 0.2; output = 0.01; record = (y, q); }
}
"""

BALL = """
component Ball {
    var h [m], v [m/s];
    init h = 1;
    der(h) = v;
    der(v) = -9.81;
    when h < 0 { terminate("hit the ground"); }
    simulate { stop = 2; output = 0.01; record = (h, v); }
}
"""

THERMOSTAT = """
component Room {
    param Boolean heating = true;
    param Integer stages = 2;
    var T [K];
    discrete Boolean on = false;
    discrete Integer switches;
    init T = 285;
    on = heating and (pre(on) and T < 295 or T < 290);
    when change(on) { switches := pre(switches) + 1; }
    der(T) = (if on then stages*2.0 else 0) - 0.1*(T - 280);
    simulate { stop = 20; output = 0.05; record = (T, on, switches); }
}
"""

# arrays of numbers: a parameter array, a state array of more than 9 (its elements' names do
# not sort in their indices' order) and a computed array
TANKS = tanks_spec(12, "stop = 5; output = 0.05; record = (h[1], h[N], q);")


def exported(cli, write, tmp_path, text, name, version, *extra):
    path = tmp_path / f"{name}_{version}.fmu"
    r = cli("export", write(f"{name}.spec", text), "--fmi", version, "-o", path, *extra)
    assert r.code == 0, r.err
    return path


def instance(path, version, kind):
    description = fmpy.read_model_description(str(path))
    unzipped = fmpy.extract(str(path))
    model = description.modelExchange if kind == "me" else description.coSimulation
    cls = {("2.0", "me"): FMU2Model, ("2.0", "cs"): FMU2Slave, ("3.0", "me"): FMU3Model,
           ("3.0", "cs"): FMU3Slave}[version, kind]
    fmu = cls(guid=description.guid, unzipDirectory=unzipped,
              modelIdentifier=model.modelIdentifier, instanceName="test")
    vrs = {v.name: v.valueReference for v in description.modelVariables}
    return fmu, vrs, description


def start(fmu, version, kind):
    """Instantiated and in Initialization Mode (the kind is the instance's class)."""
    fmu.instantiate()
    if version == "2.0":
        fmu.setupExperiment(startTime=0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0)


def get(fmu, version, vrs):
    return list(fmu.getReal(vrs) if version == "2.0" else fmu.getFloat64(vrs))


@pytest.mark.parametrize("kind", ["ModelExchange", "CoSimulation"])
def test_an_fmi3_fmu_validates_and_runs_as_polesynth_runs_it(cli, write, tmp_path, kind):
    path = exported(cli, write, tmp_path, THERMOSTAT, "room", "3.0")
    assert validate_fmu(str(path)) == []
    root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
    assert root.get("fmiVersion") == "3.0"
    types = {e.get("name"): e.tag for e in root.find("ModelVariables")}
    assert types["heating"] == "Boolean" and types["stages"] == "Int32"
    assert types["on"] == "Boolean" and types["switches"] == "Int32" and types["T"] == "Float64"
    assert types["time"] == "Float64" and sum(n.startswith("_crossing_") for n in types) >= 1
    units = root.find("UnitDefinitions")
    kelvin = next(u for u in units if u.get("name") == "K")
    assert any(d.get("name") == "degC" and float(d.get("offset")) == -273.15 for d in kelvin)
    r = cli("run", write("room.spec", THERMOSTAT), "--out", tmp_path / "room.csv")
    header, ours = read_csv(tmp_path / "room.csv")
    result = fmpy.simulate_fmu(str(path), fmi_type=kind, output=["T", "on", "switches"],
                               output_interval=0.05, relative_tolerance=1e-7)
    T = np.interp(ours[:, 0], result["time"], result["T"])
    # within 0.3 % of its range (the importer's CVode, the FMU's own RODASP in Co-Simulation)
    assert np.max(np.abs(T - ours[:, header.index("T")])) < 0.03
    # on from the start (the discrete equation at the start), off and on again with hysteresis
    assert result["on"][0] and result["switches"][-1] == ours[-1, header.index("switches")]
    assert result["switches"][-1] >= 3


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_directional_derivatives_agree_with_differences(cli, write, tmp_path, version):
    path = exported(cli, write, tmp_path, LOOP, "loop", version)
    root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
    attribute = "providesDirectionalDerivative" + ("s" if version == "3.0" else "")
    assert root.find("ModelExchange").get(attribute) == "true"
    fmu, vr, _ = instance(path, version, "me")
    start(fmu, version, "me")
    set_real = fmu.setReal if version == "2.0" else fmu.setFloat64
    set_real([vr["u"]], [1.5])
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    unknowns, knowns = [vr["der(y)"], vr["q"], vr["y"]], [vr["y"], vr["u"]]

    def values(y, u):
        fmu.setContinuousStates((ctypes.c_double * 1)(y), 1)
        set_real([vr["u"]], [u])
        return np.array(get(fmu, version, unknowns))

    y0, u0, h = 0.3, 1.5, 1e-6
    for j, direction in enumerate(([1.0, 0.0], [0.0, 1.0])):
        values(y0, u0)
        if version == "2.0":
            exact = fmu.getDirectionalDerivative(unknowns, knowns, direction)
        else:
            exact = fmu.getDirectionalDerivative(unknowns, knowns, direction, len(unknowns))
        dy, du = h * direction[0], h * direction[1]
        central = (values(y0 + dy, u0 + du) - values(y0 - dy, u0 - du)) / (2 * h)
        assert np.allclose(exact, central, rtol=1e-6, atol=1e-8), (j, exact, central)
    if version == "3.0":  # the adjoint: seed' * d(unknowns)/d(knowns)
        values(y0, u0)
        seed = [1.0, -2.0, 0.5]
        adjoint = fmu.getAdjointDerivative(unknowns, knowns, seed, len(knowns))
        columns = [fmu.getDirectionalDerivative(unknowns, knowns, e, len(unknowns))
                   for e in ([1.0, 0.0], [0.0, 1.0])]
        assert np.allclose(adjoint, [np.dot(seed, c) for c in columns], rtol=1e-12)
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_an_fmu_state_round_trips_in_the_middle_of_a_run(cli, write, tmp_path, version):
    path = exported(cli, write, tmp_path, THERMOSTAT, "room", version)
    fmu, vr, _ = instance(path, version, "cs")
    start(fmu, version, "cs")
    fmu.exitInitializationMode()
    t, dt = 0.0, 0.5
    for _ in range(10):
        fmu.doStep(t, dt)
        t += dt
    state = fmu.getFMUState() if version == "3.0" else fmu.getFMUstate()
    data = fmu.serializeFMUState(state) if version == "3.0" else fmu.serializeFMUstate(state)
    run_on = []
    for _ in range(10):
        fmu.doStep(t + len(run_on) * dt, dt)
        run_on.append(get(fmu, version, [vr["T"]])[0])
    # back to the middle, by the serialized bytes: the same run again, to the last bit
    again_state = fmu.deserializeFMUState(data) if version == "3.0" else \
        fmu.deSerializeFMUstate(data)
    (fmu.setFMUState if version == "3.0" else fmu.setFMUstate)(again_state)
    again = []
    for _ in range(10):
        fmu.doStep(t + len(again) * dt, dt)
        again.append(get(fmu, version, [vr["T"]])[0])
    assert again == run_on and len(set(run_on)) > 1
    fmu.terminate()
    fmu.freeInstance()


def test_terminate_in_co_simulation_as_the_standard_asks(cli, write, tmp_path):
    path = exported(cli, write, tmp_path, BALL, "ball", "2.0")
    fmu, vr, _ = instance(path, "2.0", "cs")
    fmu.instantiate()
    for attempt in range(2):  # again after fmi2Reset: the same
        fmu.setupExperiment(startTime=0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        t, status = 0.0, 0
        while t < 1:
            try:
                fmu.doStep(t, 0.1)
            except FMICallException as exc:
                status = exc.status
                break
            t += 0.1
        assert status == 2  # fmi2Discard, in the step that holds the terminate time
        terminated, last = fmpy.fmi2.fmi2Boolean(), fmpy.fmi2.fmi2Real()
        fmu.fmi2GetBooleanStatus(fmu.component, 3, ctypes.byref(terminated))  # fmi2Terminated
        fmu.fmi2GetRealStatus(fmu.component, 2, ctypes.byref(last))  # fmi2LastSuccessfulTime
        assert terminated.value and last.value == pytest.approx(np.sqrt(2 / 9.81), abs=1e-4)
        assert t == pytest.approx(0.4), attempt
        fmu.reset()
    fmu.freeInstance()
    # its message, to the importer's logger as the run's summary line
    said = []
    fmpy_simulate_logged(path, said, fmi_type="CoSimulation")
    assert b"terminated at t = 0.451524 s: hit the ground" in said
    # in FMI 3.0: fmi3OK with terminateSimulation and the last successful time
    path = exported(cli, write, tmp_path, BALL, "ball", "3.0")
    fmu, vr, _ = instance(path, "3.0", "cs")
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0)
    fmu.exitInitializationMode()
    t = 0.0
    while True:
        event, terminate, early, last = fmu.doStep(t, 0.1)
        if terminate:
            break
        t += 0.1
    assert last == pytest.approx(np.sqrt(2 / 9.81), abs=1e-4) and t < 1
    fmu.freeInstance()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_initialization_mode_gives_the_initial_unknowns(cli, write, tmp_path, version):
    path = exported(cli, write, tmp_path, THERMOSTAT, "room", version)
    fmu, vr, _ = instance(path, version, "me")
    start(fmu, version, "me")
    # the discrete equation at the start: heating from t = 0 in a room at 285 K
    if version == "2.0":
        assert fmu.getBoolean([0])  # `heating` (a parameter): Booleans from 0
    derivative = get(fmu, version, [vr["der(T)"]])[0]
    assert derivative == pytest.approx(2 * 2.0 - 0.1 * 5)  # heating: on in Initialization Mode
    fmu.exitInitializationMode()
    assert get(fmu, version, [vr["der(T)"]])[0] == derivative
    fmu.terminate()
    fmu.freeInstance()


def test_a_parameter_set_by_the_importer_wins_over_the_one_it_follows(cli, write, tmp_path):
    path = exported(cli, write, tmp_path, LOOP, "loop", "2.0")
    signal = np.array([(0.0, 1.0)], dtype=[("time", float), ("u", float)])

    def q_at_end(values):
        r = fmpy.simulate_fmu(str(path), start_values=values, input=signal, output=["q"],
                              stop_time=0.01)
        return r["q"][0]

    # q = w*y + k2 with y = 0 at the start: k2 follows K (2*K) until it is set
    assert q_at_end({"K": 3}) == pytest.approx(6)
    assert q_at_end({"K": 3, "k2": 4}) == pytest.approx(4)
    # as `polesynth run --set K=3` has it
    top = LOOP.replace("    simulate", "    u = 1;\n    simulate")
    r = cli("run", write("top.spec", top), "--set", "K=3", "--stop", "1e-9")
    assert "q = 6\n" in r.out, r.out + r.err


def test_an_fmi3_source_fmu_builds_with_cmake(cli, write, tmp_path):
    if shutil.which("cmake") is None:
        pytest.skip("no cmake")
    from fmpy.build import build_platform_binary

    path = exported(cli, write, tmp_path, THERMOSTAT, "room", "3.0", "--source-only")
    unzipped = tmp_path / "room"
    zipfile.ZipFile(path).extractall(unzipped)
    assert validate_fmu(str(unzipped)) == []
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipped, build_dir=tmp_path / "build")
    result = fmpy.simulate_fmu(str(unzipped), output=["T"], stop_time=1)
    assert result["T"][0] == pytest.approx(285)


def test_an_export_writes_an_fmu_that_runs_or_refuses(cli, write, tmp_path):
    # a name of 300 characters (its binary's file name would pass 255 bytes), a model without
    # states; a doc with a tab (control characters the parser refuses)
    name = "Q" * 300
    text = f"""
    /// a doc with\ta tab
    component {name} {{
        param a = 2 "tab\tin a string";
        var y;
        y = a*time;
        simulate {{ stop = 1; output = 0.5; record = (y); }}
    }}
    """
    path = exported(cli, write, tmp_path, text, "odd", "2.0")
    assert validate_fmu(str(path)) == []
    result = fmpy.simulate_fmu(str(path), output=["y"], stop_time=1, output_interval=0.5)
    assert np.allclose(result["y"], 2 * result["time"])
    # a default that overflows: refused at the export by name, no FMU
    for default, says in (("a*1e200", "`b` = inf by default: an FMU's start values are finite"),
                          ("a^2", ":3:11: error: a number too large for a float in the "
                                  "default of `b`")):
        r = cli("export", write("inf.spec", f"""
        component Big {{
            param a = 1e200;
            param b = {default};
            var x;
            der(x) = -b*x;
            simulate {{ stop = 1; }}
        }}
        """), "--fmi", "3.0", "-o", tmp_path / "inf.fmu")
        assert r.code == 1 and says in r.err, r.err
        assert not (tmp_path / "inf.fmu").exists()


def test_a_chattering_model_exports_in_bounded_time(tmp_path):
    # the export's run for the scales stops at its bound of events (it took over 120 s)
    spec = Path(__file__).parent / "specs" / "chattering_branch.spec"
    done = subprocess.run([str(Path(sys.executable).parent / "polesynth"), "export", str(spec),
                           "--fmi", "2.0", "-o", str(tmp_path / "c.fmu")], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert validate_fmu(str(tmp_path / "c.fmu")) == []


def test_fmi3_declares_arrays_as_arrays_and_runs_them(cli, write, tmp_path):
    path = exported(cli, write, tmp_path, TANKS, "tanks", "3.0")
    assert validate_fmu(str(path)) == []
    root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
    found = {e.get("name"): e for e in root.find("ModelVariables")}
    sizes = {n: int(e.find("Dimension").get("start")) for n, e in found.items()
             if e.find("Dimension") is not None}
    assert sizes == {"A": 12, "h": 12, "der(h)": 12, "q": 13}
    assert not any("[" in n for n in found)  # no element declared on its own
    assert found["der(h)"].get("derivative") == found["h"].get("valueReference")
    assert found["A"].get("start").split() == ["2.0"] * 12
    assert found["A"].get("description") == "the tanks' areas"
    cli("run", write("tanks.spec", TANKS), "--out", tmp_path / "tanks.csv")
    header, ours = read_csv(tmp_path / "tanks.csv")
    for kind in ("ModelExchange", "CoSimulation"):
        result = fmpy.simulate_fmu(str(path), fmi_type=kind, output=["h", "q"],
                                   output_interval=0.05, relative_tolerance=1e-8)
        assert result["h"].shape[1:] == (12,) and result["q"].shape[1:] == (13,)
        for column, name in ((result["h"][:, 11], "h[12]"), (result["q"][:, 12], "q[13]")):
            theirs = np.interp(ours[:, 0], result["time"], column)
            assert np.max(np.abs(theirs - ours[:, header.index(name)])) < 1e-4, (kind, name)


def test_fmi3_arrays_by_their_value_references(cli, write, tmp_path):
    """An array's one value reference stands for its elements in their indices' order, in
    fmi3Get/SetFloat64 and the directional derivatives; an element's own is none."""
    path = exported(cli, write, tmp_path, TANKS, "tanks", "3.0")
    fmu, vr, _ = instance(path, "3.0", "me")
    start(fmu, "3.0", "me")
    areas = [1.0 + i for i in range(12)]
    fmu.setFloat64([vr["A"]], areas)
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    states = np.linspace(2.0, 0.5, 12)
    fmu.setContinuousStates((ctypes.c_double * 12)(*states), 12)
    h = np.array(fmu.getFloat64([vr["h"]], 12))
    assert sorted(h) == sorted(states)  # the states' order is the FMU's own

    def flows(h):
        return np.concatenate([[0.2], 0.5 * (h[:-1] - h[1:]), [0.5 * h[-1]]])

    def derivatives(h):
        q = flows(h)
        return (q[:-1] - q[1:]) / np.array(areas)

    assert np.allclose(fmu.getFloat64([vr["q"]], 13), flows(h), rtol=1e-12)
    got = fmu.getFloat64([vr["k"], vr["der(h)"], vr["Q"]], 14)
    assert got[0] == 0.5 and got[-1] == 0.2
    assert np.allclose(got[1:-1], derivatives(h), rtol=1e-12, atol=1e-15)
    for values in (12, 15):  # nValues other than the values the references stand for
        with pytest.raises(FMICallException):
            fmu.getFloat64([vr["h"], vr["k"]], values)
    with pytest.raises(FMICallException):  # h[2]'s Real is no value reference of the FMU
        fmu.getFloat64([int(vr["h"]) + 1])
    for j in (0, 5, 11):
        seed = np.eye(12)[j]
        column = fmu.getDirectionalDerivative([vr["der(h)"]], [vr["h"]], list(seed), 12)
        assert np.allclose(column, derivatives(h + seed) - derivatives(h), atol=1e-12), j
    fmu.terminate()
    fmu.freeInstance()
