"""Sweeps: the members of a family of curves, a grid, or a Monte-Carlo study."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError


@dataclass(frozen=True)
class Members:
    """The batch of a run: each swept parameter's values (one per member) and the labels."""

    values: dict[str, np.ndarray]
    labels: list[str]  # "" for a single run, "Uamp=2", "Uamp=2;p1=7e+06", "#17"
    monte_carlo: bool

    @property
    def size(self) -> int:
        return len(self.labels)


def _label_value(v: float, kind: str = "Real") -> str:
    if kind == "Boolean":
        return "true" if v else "false"
    return format(float(v), ".12g")


def expand(sweeps, seed: int = 0, types=None) -> Members:
    """Lists and linspaces cross into a grid, the first varying slowest; random sweeps with the
    same number of samples are drawn jointly (member k takes the k-th sample of each). `types`:
    the Integer and Boolean parameters (model_api's TYPES), whose values are checked."""
    types = types or {}
    if not sweeps:
        return Members({}, [""], False)
    for name, kind, args, place in sweeps:
        if name in types:
            _typed_sweep(name, types[name], kind, args, place)
    rng = None  # made where a sweep is random (making it costs more than a grid)
    axes: list[tuple[list[str], np.ndarray, bool]] = []  # (names, values (n, k), random?)
    random_groups: dict[int, int] = {}
    for name, kind, args, place in sweeps:
        if kind == "list":
            values = np.array([float(a) for a in args])
            axes.append(([name], values[:, None], False))
            continue
        n = _count(name, args[2], place)
        if kind == "linspace":
            axes.append(([name], np.linspace(float(args[0]), float(args[1]), n)[:, None], False))
            continue
        rng = rng or np.random.default_rng(int(seed))
        if kind == "normal":
            sd = float(args[1])
            if sd < 0:
                raise ModelError(f"sweep of `{name}`: the standard deviation must not be negative",
                                 place)
            sample = rng.normal(float(args[0]), sd, n)
        else:
            lo, hi = float(args[0]), float(args[1])
            if hi < lo:
                raise ModelError(f"sweep of `{name}`: uniform({lo:g}, {hi:g}) has hi < lo", place)
            sample = rng.uniform(lo, hi, n)
        if n in random_groups:
            names, values, _ = axes[random_groups[n]]
            axes[random_groups[n]] = (names + [name], np.column_stack([values, sample]), True)
        else:
            random_groups[n] = len(axes)
            axes.append(([name], sample[:, None], True))
    monte_carlo = any(r for _, _, r in axes)
    grids = np.meshgrid(*[np.arange(len(v)) for _, v, _ in axes], indexing="ij")
    picks = [g.ravel() for g in grids]
    values: dict[str, np.ndarray] = {}
    for (names, table, _), pick in zip(axes, picks):
        for j, name in enumerate(names):
            values[name] = table[pick, j]
    size = len(picks[0])
    labels = []
    for k in range(size):
        if monte_carlo:
            labels.append(f"#{k}")
        else:
            labels.append(";".join(f"{n}={_label_value(values[n][k], types.get(n, 'Real'))}"
                                   for n in values))
    return Members(values, labels, monte_carlo)


def _typed_sweep(name, kind, how, args, place) -> None:
    """A sweep of an Integer parameter takes whole numbers, of a Boolean true and false."""
    if how in ("normal", "uniform"):
        raise ModelError(f"sweep of `{name}`: `{how}` draws Reals, and `{name}` is "
                         f"{'an Integer' if kind == 'Integer' else 'a Boolean'}; sweep it over "
                         "a list", place)
    values = [float(a) for a in args] if how == "list" else \
        list(np.linspace(float(args[0]), float(args[1]), _count(name, args[2], place)))
    for v in values:
        if kind == "Integer" and not float(v).is_integer():
            raise ModelError(f"sweep of `{name}`: `{name}` is an Integer, and {v:g} is not a "
                             "whole number", place)
        if kind == "Boolean" and (how != "list" or v not in (0.0, 1.0)):
            raise ModelError(f"sweep of `{name}`: `{name}` is a Boolean; sweep it over "
                             "`[false, true]`", place)


def _count(name, n, place) -> int:
    value = float(n)
    if not value.is_integer() or value < 1:
        raise ModelError(f"sweep of `{name}`: the number of samples must be a whole number of "
                         f"at least 1, not {value:g}", place)
    return int(value)
