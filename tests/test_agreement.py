"""The fast part of the agreement suite (`make agree` runs all of it): the finding specs, a
generated corpus of hybrid models and a few of the project's specs, on the Python and the
native backend and, with a C compiler, as FMUs; and the comparison itself, which must see a
difference."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

import agreement
from agreement import ROOT, Case, Run, check_case, compare, spec_cases
from corpus import write_corpus

FAST_SPECS = ["examples/sources.spec", "examples/integrators.spec",
              "msl/ControlledTemperature.spec", "servovalve/end_stop.spec"]


def assert_agree(outcomes):
    bad = [f"{o.backend}: {o.detail}" for o in outcomes if o.verdict == "disagrees"]
    assert not bad, bad
    assert any(o.verdict == "agrees" for o in outcomes)


# the MSL examples of tests/specs/msl whose reference runs take a second or less; `make agree`
# runs them all, and the library's specs of tests/specs/library on every backend (the
# library's tests check them against their closed forms on the native one)
FAST_MSL = ("ElasticBearing", "SlewRateLimiter")
FINDINGS = [c for c in spec_cases(ROOT / "tests" / "specs") if "/library/" not in c.path
            and ("/msl/" not in c.path or any(name in c.path for name in FAST_MSL))]


@pytest.mark.parametrize("case", FINDINGS, ids=lambda c: c.name)
def test_the_finding_specs_agree(case):
    assert_agree(check_case(case))


@pytest.mark.parametrize("path", FAST_SPECS)
def test_project_specs_agree(path):
    assert_agree(check_case(Case(str(ROOT / "specs" / path))))


def test_a_generated_corpus_agrees(tmp_path):
    for path in write_corpus(tmp_path, 12):  # `make agree`: 40
        assert_agree(check_case(Case(str(path))))


@pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                    reason="no C compiler to build the FMU's binary")
def test_generated_models_agree_as_fmus(tmp_path):
    pytest.importorskip("fmpy")
    for path in write_corpus(tmp_path, 2, first=2):  # 2 counts with a discrete: none drifts
        outcomes = check_case(Case(str(path)), fmu=True)
        assert {o.backend for o in outcomes} >= {"fmu-me", "fmu-cs"}
        assert_agree(outcomes)


@pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                    reason="no C compiler to build the FMU's binary")
def test_the_servovalve_at_rest_starts_as_an_fmu():
    """Every unknown and scale 0: the C Newton iteration stops at round-off, as the Python
    one does, instead of asking for a step below 1e-12 of a scale of 0."""
    pytest.importorskip("fmpy")
    case = Case(str(ROOT / "tests" / "specs" / "servovalve_cases.spec"), "Rest")
    outcomes = check_case(case, fmu=True)
    assert {o.backend for o in outcomes} >= {"fmu-me", "fmu-cs"}
    assert_agree(outcomes)


def reference_run():
    times = np.linspace(0, 1, 11)
    return Run(times, {"x": np.sin(times)[:, None], "n": (times > 0.45)[:, None] * 1.0},
               [[0.45]], discrete={"n"})


def test_the_comparison_sees_every_kind_of_difference():
    ref = reference_run()
    assert compare(ref, reference_run(), 1e-9) is None
    off = reference_run()
    off.series["x"] = off.series["x"] * 1.01
    assert "`x` leaves the tube at t = 1 s" in compare(ref, off, 1e-9)
    extra = reference_run()
    extra.events = [[0.45, 0.8]]
    assert "2 events, the reference 1" in compare(ref, extra, 1e-9)
    late = reference_run()
    late.events = [[0.46]]
    assert "an event 0.01 s from the reference's" in compare(ref, late, 1e-9)
    flag = reference_run()
    flag.series["n"] = flag.series["n"] + 1e-15 * (np.arange(11) == 9)[:, None]
    assert "discrete `n` is [1.000000000000001] at t = 0.9 s" in compare(ref, flag, 1e-9)
    failed = Run(np.zeros(0), {}, None, error="x.spec:1:1: error: the model chatters")
    assert "fails: x.spec:1:1: error: the model chatters" in compare(ref, failed, 1e-9)
    assert "the reference fails" in compare(failed, ref, 1e-9)
    assert compare(failed, failed, 1e-9) is None


def test_a_refusal_is_not_a_disagreement(monkeypatch):
    case = Case(str(ROOT / "tests" / "specs" / "discrete_drift.spec"))
    real = agreement.run_backend

    def refusing(case, backend, settings=None):
        got = real(case, backend, settings)
        if backend == "native":
            got.refused = "a host function takes part"
        return got

    monkeypatch.setattr(agreement, "run_backend", refusing)
    verdicts = {o.backend: o.verdict for o in check_case(case)}
    assert verdicts == {"python": "agrees", "native": "refuses"}
