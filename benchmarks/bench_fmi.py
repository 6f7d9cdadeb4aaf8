"""FMI export (docs/fmi.md): the time to export the servovalve's Fig. 4 as an FMU, FMI 2.0 and
3.0 (tracing, CasADi's C, the C compiler), and FMPy's run of it, Model Exchange (FMPy's CVode)
and Co-Simulation (the FMU's own RODASP), beside `polesynth run` of the same model in
process; and chains of 300 and 2,000 states (array_chain_spec), their export and their runs (the
Co-Simulation solver's LU on the Jacobian's pattern, a band here).

    .venv/bin/python benchmarks/bench_fmi.py
"""

from __future__ import annotations

import os
import tempfile
import time

from chain_spec import array_chain_spec
from common import ROOT, best_of, table

FIG4 = ROOT / "specs" / "servovalve" / "fig4_step.spec"
# 18 filters of up to sixth order (65 states) fed with sines of up to 40 Hz, rtol 1e-8
FILTERS = ROOT / "tests" / "specs" / "library" / "blocks" / "filters.spec"


def main() -> None:
    os.environ["POLESYNTH_CACHE"] = tempfile.mkdtemp(prefix="polesynth-bench-")
    import fmpy

    import polesynth as ps
    from polesynth.cli import main as cli

    path = os.path.join(tempfile.mkdtemp(), "fig4.fmu")
    began = time.perf_counter()
    assert cli(["export", str(FIG4), "--fmi", "2.0", "-o", path]) == 0
    cold = time.perf_counter() - began
    warm = best_of(3, lambda: _timed(lambda: cli(["export", str(FIG4), "--fmi", "2.0", "-o",
                                                   path])))
    model = ps.load(str(FIG4))
    model.run(Uamp=8)  # compiled and traced
    rows = [["export (compile, trace, C, cc), cold", f"{cold:.2f} s"],
            ["export, the model compiled", f"{warm:.2f} s"]]
    for label, fn in (
            ("polesynth run, native (IDAS), in process", lambda: model.run(Uamp=8)),
            ("polesynth run, Python (lsoda), in process",
             lambda: model.run(Uamp=8, backend="python")),
            ("FMPy, Model Exchange (FMPy's CVode)", lambda: fmpy.simulate_fmu(
                path, fmi_type="ModelExchange", start_values={"Uamp": 8}, output=["sv.z"],
                output_interval=1e-4, relative_tolerance=1e-6)),
            ("FMPy, Co-Simulation (the FMU's RODASP)", lambda: fmpy.simulate_fmu(
                path, fmi_type="CoSimulation", start_values={"Uamp": 8}, output=["sv.z"],
                output_interval=1e-4, relative_tolerance=1e-6))):
        rows.append([label, f"{best_of(5, lambda: _timed(fn)) * 1000:.0f} ms"])
    path3 = os.path.join(tempfile.mkdtemp(), "fig4_3.fmu")
    rows.append(["export, FMI 3.0, the model compiled", f"{best_of(3, lambda: _timed(lambda: cli(['export', str(FIG4), '--fmi', '3.0', '-o', path3]))):.2f} s"])
    for kind in ("ModelExchange", "CoSimulation"):
        rows.append([f"FMPy, FMI 3.0, {kind}", f"{best_of(5, lambda: _timed(lambda: fmpy.simulate_fmu(path3, fmi_type=kind, start_values={'Uamp': 8}, output=['sv.z'], output_interval=1e-4, relative_tolerance=1e-6))) * 1000:.0f} ms"])
    print("Fig. 4 at 8 V (one curve, 601 samples), best of 5:")
    print(table(rows, ["what", "time"]))

    for n in (300, 2000):
        folder = tempfile.mkdtemp()
        chain = os.path.join(folder, "chain.spec")
        with open(chain, "w") as f:
            f.write(array_chain_spec(n))
        fmu = os.path.join(folder, "chain.fmu")
        began = time.perf_counter()
        assert cli(["export", chain, "--fmi", "2.0", "-o", fmu]) == 0
        rows = [["export (compile, trace, C, cc), cold", f"{time.perf_counter() - began:.1f} s"],
                ["model.c", f"{_model_c_size(fmu) / 1e6:.1f} MB"]]
        for kind in ("ModelExchange", "CoSimulation"):
            seconds = best_of(3, lambda: _timed(lambda: fmpy.simulate_fmu(
                fmu, fmi_type=kind, output_interval=1e-4)))
            rows.append([f"FMPy, {kind}, 1 ms", f"{seconds:.2f} s"])
        print(f"A chain of {n:,} first-order stages ({n:,} states), FMI 2.0, best of 3:")
        print(table(rows, ["what", "figure"]))

    fmu = os.path.join(tempfile.mkdtemp(), "filters.fmu")
    assert cli(["export", str(FILTERS), "--fmi", "2.0", "-o", fmu]) == 0
    rows = []
    for kind in ("ModelExchange", "CoSimulation"):
        seconds = best_of(3, lambda: _timed(lambda: fmpy.simulate_fmu(
            fmu, fmi_type=kind, relative_tolerance=1e-8)))
        rows.append([f"FMPy, {kind}, 4 s", f"{seconds:.2f} s"])
    print("The filters of tests/specs/library/blocks (65 states), rtol 1e-8, best of 3:")
    print(table(rows, ["what", "figure"]))


def _model_c_size(fmu: str) -> int:
    import zipfile

    return zipfile.ZipFile(fmu).getinfo("sources/model.c").file_size


def _timed(fn) -> float:
    began = time.perf_counter()
    fn()
    return time.perf_counter() - began


if __name__ == "__main__":
    main()
