"""Studies in chunks (docs/studies.md): the servovalve's Monte Carlo of 10,000 members in one
process, on one and on two local Dask workers (members a second); and the peak memory of a
100,000-member study kept as a summary in a results folder, against the same study gathered
whole into one results file.

    .venv/bin/python benchmarks/bench_studies.py [--members N]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

from common import POLESYNTH, ROOT, table

MONTE_CARLO = ROOT / "benchmarks" / "specs" / "fig4_variants.spec"
LIGHT = """
/// A damped oscillator whose time constant is scattered: a study of many light members.
component Light {
    param tau = 1 [s];
    param n = 100000;
    var x [m], v [m/s];
    init x = 1;
    der(x) = v;
    der(v) = -x/tau^2 - 0.1*v/tau;
    simulate { stop = 10; output = 0.1; record = (x, v); seed = 4;
               sweep tau = uniform(0.5, 1.5, n); }
}
"""


def timed(*args, env) -> tuple[float, int, str]:
    """(seconds, peak memory of the process and its children in MiB, standard output)."""
    code = ("import resource, subprocess, sys, time\n"
            "began = time.perf_counter()\n"
            f"done = subprocess.run({[*POLESYNTH, *map(str, args)]!r}, capture_output=True, "
            "text=True)\n"
            "seconds = time.perf_counter() - began\n"
            "peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss // 1024\n"
            "sys.stderr.write(done.stderr)\n"
            "print(seconds, peak, done.returncode)\n"
            "print(done.stdout)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, cwd=ROOT)
    first, _, rest = out.stdout.partition("\n")
    seconds, peak, status = first.split()
    if status != "0":
        raise SystemExit(f"polesynth {' '.join(map(str, args))} failed:\n{out.stderr}")
    return float(seconds), int(peak), rest


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--members", type=int, default=10000)
    args = parser.parse_args()
    env = {**os.environ, "POLESYNTH_CACHE": tempfile.mkdtemp(prefix="polesynth-bench-")}
    work = tempfile.mkdtemp(prefix="polesynth-study-")
    common = [MONTE_CARLO, "--component", "Fig4MonteCarlo", "--set", f"members={args.members}"]
    timed("run", *common, "--set", "members=10", env=env)  # compiled, into the cache
    rows = []
    for label, extra in (("one process", []), ("1 Dask worker", ["--workers", "1"]),
                         ("2 Dask workers", ["--workers", "2"])):
        seconds, _, _ = timed("run", *common, *extra, "--out", os.path.join(work, "mc.npz"),
                              env=env)
        rows.append([label, f"{seconds:.1f} s", f"{args.members / seconds:.0f}"])
    print(f"The servovalve's Monte Carlo (Fig. 4 at 8 V), {args.members} members, whole "
          "process, model compiled:")
    print(table(rows, ["where", "time", "members/s"]))

    light = os.path.join(work, "light.spec")
    with open(light, "w") as f:
        f.write(LIGHT)
    timed("run", light, "--set", "n=10", env=env)
    rows = []
    for label, out in (("summary in a folder", os.path.join(work, "folder")),
                       ("every trajectory in one .npz", os.path.join(work, "all.npz"))):
        seconds, peak, _ = timed("run", light, "--out", out, env=env)
        rows.append([label, f"{seconds:.1f} s", f"{peak} MiB"])
    print()
    print("A study of 100,000 light members (101 samples, 2 recorded variables):")
    print(table(rows, ["kept", "time", "peak memory"]))
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
