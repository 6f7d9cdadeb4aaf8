"""Large models with their arrays kept whole, end to end (a fresh process, an empty cache): the
3-D heat block of N^3 cells (`heat_spec.py`) over its time L^2/alpha with BDF on the native
backend, and the library's Pipeline of many segments; the size of the generated module, the
time and the peak memory of `polesynth run`."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from common import table
from heat_spec import heat_block_spec, pipeline_spec

POLESYNTH = Path(sys.executable).parent / "polesynth"

# what the line records, run through its wave or from its steady state
RECORD = "record = (pipe.p[1], pipe.q_b);"
# the steady drop along the line (Hagen-Poiseuille): 128 rho nu L Q/(pi d^4)
POISEUILLE = 128 * 853 * 32e-6 * 2 * 2e-5 / (3.141592653589793 * 0.004 ** 4)
# the wave's pressure step at the inlet (Joukowsky): rho*c*Q/A, c = sqrt(B/rho)
JOUKOWSKY = 853 * (1.4e9 / 853) ** 0.5 * 2e-5 / (3.141592653589793 * 0.004 ** 2 / 4)


def measured(path: Path, folder: Path) -> tuple[float, float, int]:
    """(seconds, peak GiB of `polesynth run`, bytes of the generated module)."""
    env = {**os.environ, "POLESYNTH_CACHE": str(folder / f"cache-{path.stem}")}
    t0 = time.perf_counter()
    done = subprocess.run(["/usr/bin/time", "-f", "%M", str(POLESYNTH), "run", str(path),
                           "--backend", "native", "--out", str(path.with_suffix(".csv"))],
                          env=env, capture_output=True, text=True)
    seconds = time.perf_counter() - t0
    if done.returncode != 0:
        raise SystemExit(done.stderr)
    peak = int(re.findall(r"^(\d+)$", done.stderr, re.M)[-1]) / 2 ** 20
    module = folder / f"{path.stem}.py"
    subprocess.run([str(POLESYNTH), "compile", str(path), "-o", str(module)], env=env,
                   check=True, capture_output=True)
    return seconds, peak, module.stat().st_size


def main(cells, segments, steady=()):
    folder = Path(tempfile.mkdtemp(prefix="large-"))
    rows = []
    for n in cells:
        path = folder / f"heat{n}.spec"
        path.write_text(heat_block_spec(n))
        seconds, peak, size = measured(path, folder)
        rows.append((f"heat block {n}^3 = {n ** 3:,} cells", f"{seconds:.1f}", f"{peak:.2f}",
                     f"{size:,}"))
        print(rows[-1], flush=True)
    for n in segments:
        path = folder / f"line{n}.spec"
        stop = 1e-3 * 1000 / n
        # until the pressure wave is 640 segments on (at 1281 m/s)
        path.write_text(pipeline_spec(n, f"stop = {stop:g}; method = bdf; rtol = 1e-8; "
                                         f"output = {stop / 10:g}; {RECORD}"))
        seconds, peak, size = measured(path, folder)
        inlet = float(path.with_suffix(".csv").read_text().splitlines()[-1].split(",")[1])
        rows.append((f"Pipeline of {n:,} segments ({2 * n:,} states), {stop * 1e3:g} ms "
                     f"(inlet {(inlet - 1e5) / JOUKOWSKY:.4f} of Joukowsky's step)",
                     f"{seconds:.1f}", f"{peak:.2f}", f"{size:,}"))
        print(rows[-1], flush=True)
    for n in steady:
        path = folder / f"steady{n}.spec"
        # a moment's run records the steady state
        path.write_text(pipeline_spec(n, "init = steady; stop = 1e-7; method = bdf; "
                                         f"rtol = 1e-8; output = 1e-7; {RECORD}"))
        seconds, peak, size = measured(path, folder)
        inlet = float(path.with_suffix(".csv").read_text().splitlines()[-1].split(",")[1])
        rows.append((f"Pipeline of {n:,} segments, init = steady (drop {(inlet - 1e5) / POISEUILLE - 1:+.1e} "
                     "of Hagen-Poiseuille's)", f"{seconds:.1f}", f"{peak:.2f}", f"{size:,}"))
        print(rows[-1], flush=True)
    print()
    print(table(rows, ("model", "run end to end s", "peak GiB", "module bytes")))


if __name__ == "__main__":
    # bench_large.py [N ...] [--segments n,n]: the heat blocks of N^3 cells, the pipelines
    # (through their wave, and in their steady state)
    args = sys.argv[1:]
    lines = [1_000, 10_000]
    if "--segments" in args:
        at = args.index("--segments")
        lines = [int(n) for n in args[at + 1].split(",") if n]
        del args[at:at + 2]
    main([int(a) for a in args] or [22, 46, 100], lines, lines)
