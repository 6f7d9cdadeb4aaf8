"""The native backend against the Python backend and the CasADi peer
(benchmarks/peers/servovalve_casadi.py), measured side by side in one run: Fig. 4 in process,
Fig. 4 as a whole process (cold and from the cache), Fig. 4 with the fixed-step methods, the
1,000-member Monte Carlo, and how far the backends' trajectories are apart.

    python benchmarks/bench_native.py [--quick]
"""

from __future__ import annotations

import sys
import time

import numpy as np

from common import ROOT, best_of, fresh_cache, table, timed_cli

sys.path.insert(0, str(ROOT / "benchmarks" / "peers"))

import servovalve_casadi as peer  # noqa: E402

FIG4 = ROOT / "specs" / "servovalve" / "fig4_step.spec"
VARIANTS = ROOT / "benchmarks" / "specs" / "fig4_variants.spec"
STROKE = 6.8e-4


def in_process(rounds: int = 30):
    """Best of `rounds` of each, the native backend and the peer taking turns (a busy moment
    of the machine falls on both), the Python backend best of 5. The native backend's
    recording in machine code where the machine has a C compiler (built in the background
    by the first run: two seconds of runs first)."""
    from polesynth import load
    from polesynth.runtime.simulation import run

    model = load(str(FIG4)).module
    results = {backend: run(model, {}, None, backend) for backend in ("native", "python")}
    warm = time.perf_counter() + 2  # traced, and its recording built into machine code
    while time.perf_counter() < warm:
        run(model, {}, None, "native")
    ramp, rest = peer.integrators()
    both = lambda: [peer.simulate(ramp, rest, [u] + peer.DEFAULT[1:]) for u in (2.0, 8.0)]  # noqa: E731
    native, peer_time = [], []
    for _ in range(rounds):
        native.append(_timed(lambda: run(model, {}, None, "native")))
        peer_time.append(_timed(both))
    python = best_of(5, lambda: _timed(lambda: run(model, {}, None, "python")))
    rows = [("polesynth, native backend", f"{min(native) * 1000:.1f}"),
            ("polesynth, python backend", f"{python * 1000:.1f}"),
            ("CasADi peer (IDAS)", f"{min(peer_time) * 1000:.1f}")]
    z_peer = both()
    apart = np.max(np.abs(results["native"]["sv.z"] - results["python"]["sv.z"])) / STROKE
    apart_peer = max(np.max(np.abs(results["native"]["sv.z"][1:, k] - z_peer[k])) / STROKE
                     for k in range(2))
    return table(rows, ("Fig. 4, both curves, model compiled, in process", "milliseconds")), \
        apart, apart_peer


def _timed(fn) -> float:
    began = time.perf_counter()
    fn()
    return time.perf_counter() - began


def whole_process():
    rows = []
    for backend in ("native", "python"):
        env = fresh_cache()
        cold, _ = timed_cli("run", FIG4, "--backend", backend, env=env)
        cached = best_of(3, lambda: timed_cli("run", FIG4, "--backend", backend, env=env)[0])
        rows.append((f"polesynth, {backend} backend", f"{cold:.2f}", f"{cached:.2f}"))
    return table(rows, ("`polesynth run fig4_step.spec`, whole process", "cold s",
                        "from the cache s"))


def fixed_steps():
    """Fig. 4 with the fixed-step methods (rk4 at 5e-6 s, euler at 2e-6 s, the steps stability
    asks for) in process, the model compiled, on both backends."""
    from polesynth import load
    from polesynth.runtime.simulation import run

    model = load(str(FIG4)).module
    rows = []
    for method, step in (("rk4", 5e-6), ("euler", 2e-6)):
        settings = {"method": method, "step": step}
        results, seconds = {}, {}
        for backend in ("native", "python"):
            run(model, {}, None, backend, settings if backend == "native" else
                {**settings, "stop": 1e-4})  # traced and compiled
            began = time.perf_counter()
            results[backend] = run(model, {}, None, backend, settings)
            seconds[backend] = time.perf_counter() - began
        apart = np.max(np.abs(results["native"]["sv.z"] - results["python"]["sv.z"])) / STROKE
        rows.append((f"`{method}`, step {step:g} s", f"{seconds['native']:.2f}",
                     f"{seconds['python']:.2f}", f"{apart:.1g}"))
    return table(rows, ("Fig. 4, both curves, in process", "native s", "python s",
                        "apart (of the stroke)"))


def monte_carlo(members: int):
    rows = []
    for backend in ("native", "python"):
        env = fresh_cache()
        timed_cli("check", VARIANTS, env=env)
        timed_cli("run", VARIANTS, "--component", "Fig4MonteCarlo", "--set", "members=2",
                  "--backend", backend, env=env)  # compiled: the run alone is timed
        seconds, _ = timed_cli("run", VARIANTS, "--component", "Fig4MonteCarlo", "--set",
                               f"members={members}", "--backend", backend, "--out",
                               f"/tmp/polesynth-mc-{backend}.npz", env=env)
        rows.append((f"polesynth, {backend} backend (whole process, summary and NPZ)",
                     f"{seconds:.2f}"))
    began = time.perf_counter()
    peer.monte_carlo(members)
    rows.append(("CasADi peer (IDAS, map over 2 threads)", f"{time.perf_counter() - began:.2f}"))
    return table(rows, (f"Monte Carlo of Fig. 4, {members} members", "seconds"))


def main():
    quick = "--quick" in sys.argv
    text, apart, apart_peer = in_process()
    print(text, "\n", flush=True)
    print(f"native against python: {apart:.2g} of the stroke apart; against the peer: "
          f"{apart_peer:.2g}\n", flush=True)
    print(whole_process(), "\n", flush=True)
    print(fixed_steps(), "\n", flush=True)
    print(monte_carlo(100 if quick else 1000), flush=True)


if __name__ == "__main__":
    main()
