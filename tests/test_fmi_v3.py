"""FMUs of language v3's discrete part, checked with FMPy as the importer against `polesynth
run` of the same spec: discrete equations with `pre`, `edge` and `change`, `elsewhen`, `when
{...}` lists, `when initial()`, Integer and Boolean discrete variables and parameters. In Model
Exchange (FMPy's CVode) and Co-Simulation (the FMU's own solver) the events are where the run
has them (within 10 eventtol, as in the agreement suite: the run locates each within eventtol
after the crossing, and a switch that late moves the next crossing a little), the Integer and
Boolean values on both sides of each are the run's exactly, and so are they at every output
time away from an event."""

from __future__ import annotations

import shutil
import zipfile

import numpy as np
import pytest

from conftest import fmpy_simulate_logged

fmpy = pytest.importorskip("fmpy")
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                                reason="no C compiler to build the FMU's binary")

EVENTTOL = 1e-6
WINDOW = 10 * EVENTTOL  # how far apart the run's and the FMU's events may be
SETTINGS = f"rtol = 1e-10; atol = 1e-10; eventtol = {EVENTTOL}; events = true;"
KINDS = ["ModelExchange", "CoSimulation"]

SPECS = {
    # a discrete Boolean by a discrete equation with hysteresis through pre(), on from the
    # start in the cold room; Integers counting its edges and its changes to off
    "thermostat": """
    component Room {
        param T_set = 20 [K];
        param band = 2 [K];
        param P = 2 [K/s];
        param k = 0.1 [1/s];
        param T_out = 10 [K];
        discrete Boolean on "heater on";
        discrete Integer starts = 0 "times switched on", stops = 0;
        var T [K];
        init T = 15;
        der(T) = (if on then P else 0) - k*(T - T_out);
        on = if pre(on) then T < T_set + band else T < T_set - band;
        when edge(on) { starts := starts + 1; }
        when change(on) and not on { stops := pre(stops) + 1; }
        simulate { stop = 30; output = 0.5; SETTINGS record = (T, on, starts, stops); }
    }
    """,
    # n := pre(n) + 1 at the crossings of a sine, m := m + step at sample instants (the first
    # at the start), a discrete equation of both
    "counter": """
    component Counter {
        param Integer step = 2;
        param Boolean up = true;
        discrete Integer n = 0, m = 10, both;
        var y;
        init y = 0;
        der(y) = if up then cos(time) else -cos(time);
        both = 100*n + m;
        when y > 0.5 { n := pre(n) + 1; }
        when sample(0, 0.75) { m := m + step; }
        simulate { stop = 13; output = 0.1; SETTINGS record = (y, n, m, both); }
    }
    """,
    # of the branches that turn true only the first fires: 2 from x = 0.2, 1 from 0.3, and 3
    # from 0.7 (x > 0.3 stays true, but only a condition that turns true fires)
    "elsewhen": """
    component Chain {
        discrete Integer which = 0, fired = 0;
        var x;
        init x = 0;
        der(x) = 1 + 0.1*x;
        when x > 0.3 { which := 1; fired := fired + 1; }
        elsewhen x > 0.2 { which := 2; fired := fired + 1; }
        elsewhen x > 0.7 { which := 3; fired := fired + 1; }
        simulate { stop = 1; output = 0.05; SETTINGS record = (x, which, fired); }
    }
    """,
    # a list fires when any of its conditions turns true, once an instant however many do
    "list": """
    component Listed {
        discrete Integer listed = 0, once = 0;
        var x;
        init x = 0;
        der(x) = 1 + 0.1*x;
        when {x > 0.25, x > 0.45, sample(0.6, 1)} { listed := listed + 1; }
        when {x > 0.8, 2*x > 1.6} { once := once + 1; }
        simulate { stop = 1; output = 0.05; SETTINGS record = (x, listed, once); }
    }
    """,
    # when initial() fires once, at the start; initial() in discrete equations is true in the
    # start instant's iteration only
    "initial": """
    component Start {
        param Integer n0 = 2;
        discrete Integer starts = 0, at0, crossings = 0;
        discrete Boolean first;
        var x;
        init x = 0;
        der(x) = 1;
        first = initial();
        at0 = if initial() then 7 + n0 else 2*n0;
        when initial() { starts := starts + n0; }
        when x > 0.35 { crossings := crossings + 1; }
        simulate { stop = 1; output = 0.05; SETTINGS record = (starts, at0, first, crossings); }
    }
    """,
    # a state held exactly at 0 until a time event, then moving: the discrete equation's
    # relation turns true where it leaves 0 (an indicator exactly 0 crosses where it leaves 0)
    "leaving": """
    component Leaving {
        discrete Integer n;
        var x;
        init x = 0;
        der(x) = (if time < 0.5 then 0 else 1);
        n = (if x > 0 then 1 else 0);
        simulate { stop = 1; output = 0.05; SETTINGS record = (x, n); }
    }
    """,
}


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    """name -> (spec, FMU), each exported once, on first use."""
    from polesynth.cli import main

    folder = tmp_path_factory.mktemp("v3")
    made = {}

    def get(name):
        if name not in made:
            spec = folder / f"{name}.spec"
            spec.write_text(SPECS[name].replace("SETTINGS", SETTINGS))
            fmu = folder / f"{name}.fmu"
            assert main(["export", str(spec), "--fmi", "2.0", "-o", str(fmu)]) == 0
            if not any(n.startswith("binaries/") for n in zipfile.ZipFile(fmu).namelist()):
                pytest.skip("the FMU has no binary for this platform")
            made[name] = (spec, fmu)
        return made[name]

    return get


def polesynth_run(spec, **values):
    import polesynth as ps

    return ps.load(spec).run(values)


def typed_names(fmu) -> list[str]:
    """The FMU's Integer and Boolean variables (not the parameters)."""
    description = fmpy.read_model_description(str(fmu))
    return [v.name for v in description.modelVariables
            if v.type in ("Integer", "Boolean") and v.causality != "parameter"]


def event_pairs(times, series, names):
    """(time, values before, values after) of each instant where one of `names` changes, from
    rows with the time twice at each event (polesynth's event rows, FMPy's)."""
    table = np.column_stack([np.asarray(series[n], dtype=float).reshape(len(times), -1)[:, 0]
                             for n in names])
    return [(times[k], table[k], table[k + 1]) for k in range(len(times) - 1)
            if times[k + 1] == times[k] and np.any(table[k] != table[k + 1])]


def python_events(ours, names):
    """The run's event pairs after the start (the start instant's are the first row's)."""
    times, series = ours.with_event_rows()
    return [pair for pair in event_pairs(times, series, names) if pair[0] > times[0]]


def cs_around(fmu, instants, names, values):
    """The FMU in Co-Simulation stepped to WINDOW before and after each instant: the values
    of `names` there, as two rows an instant."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    from fmpy.simulation import apply_start_values

    description = fmpy.read_model_description(str(fmu))
    variables = {v.name: v for v in description.modelVariables}
    folder = extract(str(fmu))
    slave = FMU2Slave(guid=description.guid, unzipDirectory=folder, instanceName="v3",
                      modelIdentifier=description.coSimulation.modelIdentifier)
    rows = []
    try:
        slave.instantiate()
        slave.setupExperiment(tolerance=1e-10, startTime=0.0)
        slave.enterInitializationMode()
        apply_start_values(slave, description, dict(values))
        slave.exitInitializationMode()

        def read():
            return [float(getattr(slave, f"get{variables[n].type}")(
                [variables[n].valueReference])[0]) for n in names]

        t = 0.0
        for instant in instants:
            for target in (instant - WINDOW, instant + WINDOW):
                slave.doStep(t, target - t)
                t = target
                rows.append(read())
        slave.terminate()
    finally:
        slave.freeInstance()
        shutil.rmtree(folder, ignore_errors=True)
    return rows


def assert_agree_away_from_events(ours, result, names, instants):
    near = np.zeros(len(ours.times), dtype=bool)
    for t in instants:
        near |= np.abs(ours.times - t) <= WINDOW
    for name, values in ours.series.items():
        reference = values[:, 0]
        theirs = np.interp(ours.times, result["time"], np.asarray(result[name], dtype=float))
        if name in names:  # exact, away from the events
            assert np.array_equal(theirs[~near], reference[~near]), (name, theirs, reference)
        else:  # the tube of shared/msl/README.md
            tube = np.maximum(1e-3 * np.max(np.abs(reference)), 2e-3 * np.abs(reference))
            assert np.all(np.abs(theirs - reference)[~near] <= tube[~near]), name


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", list(SPECS))
def test_a_v3_fmu_in_fmpy_matches_its_polesynth_run(fmus, name, kind, values=None):
    spec, fmu = fmus(name)
    values = values or {}
    ours = polesynth_run(spec, **values)
    names = typed_names(fmu)
    expected = python_events(ours, names)
    assert expected, "the case has events that change its Integers or Booleans"
    instants = [t for t, _, _ in expected]
    interval = float(ours.times[1] - ours.times[0])
    result = fmpy.simulate_fmu(str(fmu), fmi_type=kind, output=list(ours.series),
                               output_interval=interval, relative_tolerance=1e-10,
                               start_values=values)
    for name_ in names:  # the start instant's event iteration
        assert float(result[name_][0]) == ours[name_][0, 0], name_
    assert_agree_away_from_events(ours, result, names, instants)
    if kind == "ModelExchange":  # FMPy's rows at the FMU's events
        got = event_pairs(result["time"], result, names)
    else:  # the FMU stepped to either side of each event
        rows = cs_around(fmu, instants, names, values)
        got = [(t, np.array(rows[2 * k]), np.array(rows[2 * k + 1]))
               for k, t in enumerate(instants)]
    assert len(got) == len(expected), ([t for t, _, _ in got], instants)
    for (t, before, after), (t_ref, before_ref, after_ref) in zip(got, expected):
        assert abs(t - t_ref) <= WINDOW, (t, t_ref)
        assert np.array_equal(before, before_ref) and np.array_equal(after, after_ref), \
            (t, names, before, before_ref, after, after_ref)


@pytest.mark.parametrize("kind", KINDS)
def test_integer_and_boolean_parameters_set_through_fmpy_act_as_set(fmus, kind):
    """fmi2SetInteger and fmi2SetBoolean on the parameters, as `--set step=3 up=false`."""
    test_a_v3_fmu_in_fmpy_matches_its_polesynth_run(fmus, "counter", kind,
                                                    values={"step": 3, "up": False})


def test_the_model_description_declares_the_types(fmus):
    _, fmu = fmus("thermostat")
    assert validate_fmu(str(fmu)) == []
    description = fmpy.read_model_description(str(fmu))
    by_name = {v.name: v for v in description.modelVariables}
    on, starts, stops, T = by_name["on"], by_name["starts"], by_name["stops"], by_name["T"]
    assert (on.type, on.variability, on.causality, on.valueReference) == (
        "Boolean", "discrete", "output", 0)
    assert (starts.type, starts.variability, starts.valueReference) == ("Integer", "discrete", 0)
    assert (stops.type, stops.valueReference) == ("Integer", 1)
    assert (T.type, T.variability) == ("Real", "continuous")
    assert "der(on)" not in by_name and len(description.derivatives) == 1
    _, fmu = fmus("counter")
    by_name = {v.name: v for v in fmpy.read_model_description(str(fmu)).modelVariables}
    step, up = by_name["step"], by_name["up"]
    assert (step.type, step.causality, step.start, step.valueReference) == (
        "Integer", "parameter", "2", 0)
    assert (up.type, up.causality, up.start, up.valueReference) == (
        "Boolean", "parameter", "true", 0)
    assert [by_name[n].valueReference for n in ("both", "m", "n")] == [1, 2, 3]


ERRORS = {
    "loop": ("""
    component Loop {
        param Boolean loop = false;
        discrete Integer a = 0;
        var y;
        init y = 0;
        der(y) = 1;
        a = if loop then pre(a) + 1 else 0;
        simulate { stop = 1; record = (y, a); }
    }
    """, {"loop": True}, "the event iteration does not settle in 100 rounds: `a` keep changing"),
    "two": ("""
    component Two {
        param Boolean both = false;
        discrete Integer a = 0;
        var y;
        init y = 0;
        der(y) = 1;
        when y > 0.5 { a := 1; }
        when y > 0.5 and both { a := 2; }
        simulate { stop = 1; record = (y, a); }
    }
    """, {"both": True}, "`a` is assigned by two `when`s at the same instant: `when y > 0.5` ("),
}


@pytest.mark.parametrize("name", list(ERRORS))
def test_the_fmu_stops_with_the_runs_error(cli, write, tmp_path, name):
    text, values, message = ERRORS[name]
    spec = write(f"{name}.spec", text)
    fmu = tmp_path / f"{name}.fmu"
    assert cli("export", spec, "--fmi", "2.0", "-o", fmu).code == 0
    r = cli("run", spec, *[a for k, v in values.items() for a in ("--set", f"{k}={v}".lower())])
    assert r.code == 1 and message in r.err
    for kind in KINDS:
        said = []
        with pytest.raises(Exception):
            fmpy_simulate_logged(fmu, said, fmi_type=kind, start_values=values)
        assert any(message in text.decode() for text in said), (kind, said)


def test_an_equation_beyond_the_unknowns_leaves_the_branches_alone(cli, write, tmp_path):
    """f_out's values are the recorded ones and the residuals and scales of the equations
    checked at every sample (LEFTOVERS): the FMU keeps room for all of them (those once
    overwrote the branches of the `if`s, and a chopper's diode conducted with its switch)."""
    spec = write("leftover.spec", """
    component Leftover {
        var a, b, x;
        init x = 1;
        der(x) = if x > 0.5 then -1 else -0.1;
        a = 1;
        b = 2*a;
        b = 2;
        simulate { stop = 1; output = 0.1; rtol = 1e-10; atol = 1e-12; record = (x); }
    }
    """)
    fmu = tmp_path / "leftover.fmu"
    assert cli("export", spec, "--fmi", "2.0", "-o", fmu).code == 0
    ours = polesynth_run(spec)
    for kind in KINDS:
        result = fmpy.simulate_fmu(str(fmu), fmi_type=kind, output=["x"], output_interval=0.1,
                                   relative_tolerance=1e-10)
        assert np.allclose(np.interp(ours.times, result["time"], result["x"]), ours["x"][:, 0],
                           atol=1e-6), kind
