"""A generated corpus of hybrid models for the agreement suite: random combinations of what
makes backends disagree (branches of `if`s on states, `when`s on discrete variables, counters,
hysteresis, `reinit`, `sample`, loop blocks, an index-2 constraint), each well posed: a lightly
damped oscillator drives them, and every threshold lies well inside its swing, so that no
crossing grazes.

    write_corpus(folder, count) -> the paths of `count` specs, the same for the same count
"""

from __future__ import annotations

import random
from pathlib import Path


def _n(value: float) -> str:
    return format(value, ".4g")


def model(seed: int) -> str:
    """The spec of model `seed`."""
    rng = random.Random(seed)
    w = rng.uniform(2, 12)  # rad/s
    periods = rng.uniform(2, 5)
    stop = periods * 2 * 3.141592653589793 / w
    zeta = rng.uniform(0.0, 0.05)
    amplitude = rng.choice([1.0, 0.01, 50.0])
    lines = [f"param w = {_n(w)}; param zeta = {_n(zeta)}; param A = {_n(amplitude)};",
             "var x1, x2;", "der(x1) = x2;"]
    force, record = [], ["x1", "x2"]
    inits = ["init x1 = A;"]
    features = [f for f in ("branch", "counter", "hysteresis", "reinit", "sample", "loop",
                            "index2", "discrete_gain") if rng.random() < 0.45]
    if not features:
        features = [rng.choice(["branch", "counter", "hysteresis"])]
    level = lambda: _n(rng.uniform(-0.5, 0.5))  # noqa: E731  a fraction of the swing
    if "branch" in features:
        lines.append(f"var F; F = if x1 > {level()}*A then {_n(rng.uniform(0.1, 1))}*w*w*A "
                     f"else {_n(-rng.uniform(0.1, 1))}*w*w*A;")
        force.append(f"{_n(rng.uniform(0.05, 0.3))}*F")
        record.append("F")
    if "counter" in features:
        lines.append("discrete n = 0;")
        lines.append(f"when x1 > {level()}*A {{ n := n + 1; }}")
        record.append("n")
    if "hysteresis" in features:
        c = _n(rng.uniform(0.1, 0.5))
        lines += ["discrete on = 0;", "var y;", "der(y) = (on - y)*w;",
                  f"when x1 > {c}*A {{ on := 1; }}", f"when x1 < -{c}*A {{ on := 0; }}"]
        record += ["on", "y"]
    if "reinit" in features:
        lines += ["var r;", "der(r) = 1;", f"when x1 < {level()}*A and x2 < 0 {{ reinit(r, 0); }}"]
        record.append("r")
    if "sample" in features:
        period = _n(stop / rng.randint(7, 23))
        lines += ["discrete held = 0;", f"when sample(0, {period}) {{ held := x1; }}"]
        record.append("held")
    if "loop" in features:
        k = _n(rng.uniform(0.2, 0.8))
        lines.append(f"var q; q + {k}*sin(q) = x1/A + {_n(rng.uniform(-1, 1))};")
        force.append(f"{_n(rng.uniform(0.01, 0.1))}*w*w*A*q")
        record.append("q")
    if "index2" in features:
        # two bodies whose speeds a rigid link keeps equal: the force in the link is
        # determined only by the constraint differentiated once
        lines += ["var v1, v2, f;", f"der(v1) = (x1 - f)/{_n(rng.uniform(0.5, 2))};",
                  f"der(v2) = (f - {_n(rng.uniform(0.1, 1))}*v2)/{_n(rng.uniform(0.5, 2))};",
                  "v1 = v2;"]
        record += ["v1", "f"]
    if "discrete_gain" in features:
        lines += ["discrete mode = 0;", f"when x2 > {_n(rng.uniform(0.1, 0.5))}*w*A "
                  "{ mode := 1 - mode; }",
                  "var g; g = (if mode == 0 then 1 else 0.5)*x1;"]
        record += ["mode", "g"]
    lines.insert(3, "der(x2) = -w*w*x1 - 2*zeta*w*x2" + "".join(f" + {f}" for f in force)
                 + ";")
    body = "\n    ".join(lines + inits)
    features_text = ", ".join(features)
    return (f"/// Generated model {seed}: {features_text}.\n"
            f"component Generated{seed} {{\n    {body}\n"
            f"    simulate {{ stop = {_n(stop)}; output = {_n(stop / 400)}; "
            f"record = ({', '.join(record)}); }}\n}}\n")


def write_corpus(folder: Path, count: int, first: int = 1) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for seed in range(first, first + count):
        path = folder / f"generated_{seed}.spec"
        path.write_text(model(seed))
        paths.append(path)
    return paths
