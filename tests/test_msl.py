"""The seven Modelica Standard Library examples of `specs/msl/`, each run through the command line
and held to its reference result by the tube test of `../shared/msl/README.md`."""

from __future__ import annotations

import pytest

from conftest import ROOT, assert_in_tube, read_csv

EXAMPLES = ("First", "Oscillator", "CauerLowPassAnalog", "Rectifier", "Filter",
            "ControlledTemperature", "DCPM_Start")


@pytest.mark.parametrize("name", EXAMPLES)
def test_msl_example_passes_the_tube(cli, tmp_path, name):
    out = tmp_path / f"{name}.csv"
    r = cli("run", ROOT / "specs" / "msl" / f"{name}.spec", "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    assert header[0] == "time"
    assert_in_tube({name: data[:, k] for k, name in enumerate(header)}, name)
