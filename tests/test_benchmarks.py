"""The benchmark inputs work, and the hand-written yardstick (an independent implementation of
the servovalve's equations) agrees with what polesynth synthesizes from the specs."""

from __future__ import annotations

import sys

import numpy as np
import pytest

from conftest import ROOT, values

sys.path.insert(0, str(ROOT / "benchmarks"))

from chain_spec import chain_spec  # noqa: E402
import handwritten_servovalve as hand  # noqa: E402


def test_chain_benchmark_spec_computes_both_directions(cli, tmp_path):
    path = tmp_path / "chain.spec"
    path.write_text(chain_spec(50))
    total = sum(1 + k % 7 for k in range(1, 51))
    out = values(cli("compute", path, "--goal", "u0, i -> un", "--set", "u0=100",
                     "--set", "i=0.5").out)
    assert out["un"] == pytest.approx(100 - 0.5 * total)
    out = values(cli("compute", path, "--goal", "u0, un -> i", "--set", "u0=100",
                     "--set", "un=0").out)
    assert out["i"] == pytest.approx(100 / total)


def test_hand_written_yardstick_agrees_with_the_synthesized_model(cli, tmp_path):
    from polesynth import load

    results = load(str(ROOT / "tests" / "specs" / "servovalve_cases.spec"), "ShortRK4")
    ours = results.run()
    for k, Uamp in enumerate((2.0, 8.0)):
        t, h, z = hand.simulate(Uamp, stop=0.004)
        z_ours = np.interp(t, ours.times, ours["sv.z"][:, k])
        h_ours = np.interp(t, ours.times, ours["sv.h"][:, k])
        assert np.max(np.abs(np.array(z) - z_ours)) < 1e-6 * np.max(np.abs(z)) + 1e-15
        assert np.max(np.abs(np.array(h) - h_ours)) < 1e-6 * np.max(np.abs(h))


def test_array_chain_benchmark_specs_agree(cli, tmp_path):
    from chain_spec import array_chain_spec

    ends = []
    for written_out in (False, True):
        path = tmp_path / f"chain{written_out}.spec"
        path.write_text(array_chain_spec(30, written_out))
        r = cli("run", path)
        assert r.code == 0, r.err
        ends.append(values(r.out)["x[30]"])
    assert ends[0] == ends[1]


def test_gear_chain_benchmark_spec_keeps_one_degree_of_freedom(cli, tmp_path):
    from chain_spec import gear_chain_spec

    path = tmp_path / "gears.spec"
    path.write_text(gear_chain_spec(20))
    r = cli("run", path)
    assert r.code == 0, r.err
    end = values(r.out)
    assert end["phi[1]"] == pytest.approx(1 / 20 / 2, rel=1e-6)  # T t^2 / (2 N J), ratio 1
    assert end["phi[20]"] == pytest.approx(end["phi[1]"], rel=1e-9)
