"""The hydraulic servo drive of the package servovalve (`ServoDrive`, in
api/library/servovalve/servo_drive.spec): its steady position error under a constant load force
against the static calculation of docs/servovalve.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import read_csv


def steady(cli, write, tmp_path, body, record):
    path = write("s.spec", "import servovalve;\n"
                           f"component S {{\n{body}\n"
                           f"simulate {{ stop = 0.002; output = 0.001; init = steady; "
                           f"record = ({', '.join(record)}); }}\n}}\n")
    out = tmp_path / "s.csv"
    r = cli("run", path, "--out", out)
    assert r.code == 0, r.err
    header, data = read_csv(out)
    columns = {name: data[:, k] for k, name in enumerate(header)}
    for name in record:  # a steady state stays where it is
        assert np.ptp(columns[name]) <= 1e-9 * max(1.0, np.max(np.abs(columns[name]))), name
    return {name: columns[name][0] for name in record}


def test_steady_error_under_a_load_force_matches_the_static_calculation(cli, write, tmp_path):
    U0 = 1e-3
    gain = steady(cli, write, tmp_path, f"Servovalve sv; sv.U = {U0};", ["sv.z"])["sv.z"] / U0
    F, Kp, A, u0, ps, pt = 2000.0, 1000.0, 8.77e-4, 2e-6, 2.1e7, 1.5e6
    drive = steady(cli, write, tmp_path, f"""
        ServoDrive drive(F_load = {F}, Kp = {Kp});
        drive.x_ref = drive.x0;""", ["drive.err", "drive.p_A", "drive.p_B", "drive.sv.z"])
    # the load pressure carries the force; the four edges, all open (|z| < u0), pass no flow
    p_load, supply = F / A, ps - pt
    r = math.sqrt((supply + p_load) / (supply - p_load))
    z = u0 * (r - 1) / (r + 1)
    assert drive["drive.p_A"] - drive["drive.p_B"] == pytest.approx(p_load, rel=1e-6)
    assert drive["drive.sv.z"] == pytest.approx(z, rel=0.02)
    assert drive["drive.err"] == pytest.approx(z / (Kp * gain), rel=0.02)
