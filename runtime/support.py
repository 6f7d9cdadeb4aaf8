"""The small helpers generated code calls: blocks, host functions, checks, and the arrays kept
whole (their boxes read and written as strided views of no copy, the state vector's part an
array takes, der(x) joined from the scalar states and the arrays)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ModelError
from .hosts import HostError, load_function
from . import newton


@dataclass
class BlockInfo:
    number: int
    tears: tuple[str, ...]
    places: list  # of the residual equations, in order
    constraint: str = ""  # for a block of constraints among states: what a failure means
    linear: bool = False  # its residuals are affine in the tears: one Newton step solves it
    regular: float = 0.0  # the best conditioning such a block has had in this process


def solve_block(system, env, start, info: BlockInfo, t, checks=None, floats=None):
    """Solve a loop block by Newton from its last solution, kept in `start` (a list: the last
    solution, then the spec's start values, which are tried when the last solution, left by a
    wild trial step of an integrator, is no start any more).

    When the iteration fails, `checks(values)` runs the assertions on the block's variables at
    its iterates, the last first: where the only solution lies outside what the model assumes
    (a flapper pressed onto a nozzle), the run stops with the model's own message rather than
    with the failure it caused."""
    iterates = []

    def residuals_and_jacobian(x, variant=system):
        residuals, jacobian, scales, values = variant(x, env)
        iterates.append(values)
        return residuals, jacobian, scales

    with_floats = None if floats is None else (lambda x: residuals_and_jacobian(x, floats))

    def from_(x0):
        if info.linear:
            return newton.solve_linear(residuals_and_jacobian, x0, info.tears, info.number,
                                       info.places, t)
        return newton.solve(residuals_and_jacobian, x0, info.tears, info.number, info.places, t,
                            floats=with_floats)

    try:
        try:
            x = from_(start[0])
        except ModelError:
            if len(start) < 2 or np.array_equal(start[0], start[1]):
                raise
            x = from_(start[1])
    except ModelError as exc:
        if checks is not None:
            for values in reversed(iterates):
                checks(*values)
        if info.constraint:
            raise ModelError(f"{exc.message}: {info.constraint}", exc.place, exc.time,
                             exc.member) from None
        raise
    start[0] = x
    if info.constraint:
        _still_determined(system, x, env, info, t)
    return iterates[-1]


# Below this fraction of its best, the conditioning of a constraint's Jacobian is taken as
# singular: the chosen states no longer determine the block's variables.
DETERMINED = 1e-3


def _still_determined(system, x, env, info: BlockInfo, t) -> None:
    """A block of constraints among states (index reduction's) must stay regular: where its
    Jacobian becomes singular, the states chosen stop determining the others (a pendulum with
    y as state at the bottom of its swing: dx/dy grows without bound), and Newton would stay on
    one branch, silently. Singular here: the smallest singular value of the Jacobian, its rows
    scaled to the size of their terms, below DETERMINED times the best the block has had (a
    measure that a variable crossing 0 leaves alone)."""
    x = np.asarray(x, dtype=float)
    residuals, jacobian, scales, _ = system(x.tolist() if x.ndim == 1 else list(x), env)
    J = np.array([[np.broadcast_to(np.asarray(j, dtype=float), x.shape[1:]) for j in row]
                  for row in jacobian])  # (n, n) or (n, n, batch)
    terms = np.abs(J).sum(axis=1)
    if info.linear:
        # affine in its tears: its Jacobian is the coefficient matrix itself, measured against
        # its own best (scaled by the terms, a row of large balanced forces would look singular)
        terms = np.ones_like(terms)
    elif scales is not None:
        terms = terms + np.array([np.broadcast_to(np.abs(np.asarray(s_, dtype=float)),
                                                  x.shape[1:]) for s_ in scales])
    with np.errstate(divide="ignore", invalid="ignore"):
        scaled = np.nan_to_num(J / terms[:, None, ...])
    matrices = scaled[None] if scaled.ndim == 2 else np.moveaxis(scaled, -1, 0)
    smallest = np.linalg.svd(matrices, compute_uv=False)[..., -1]
    info.regular = max(info.regular, float(np.max(smallest)))
    bad = smallest < DETERMINED * info.regular
    if np.any(bad):
        member = int(np.argmax(bad)) if x.ndim > 1 else None
        values = ", ".join(f"{name} = {float(np.ravel(x[i])[member or 0]):.6g}"
                           for i, name in enumerate(info.tears))
        raise ModelError(f"loop block {info.number} is singular here ({values}): "
                         f"{info.constraint}", info.places[0] if info.places else None, t,
                         member)


def tear_sensitivity(by_tears, by_states):
    """How a loop block's tears move with the states, -(dr/dtears)^-1 dr/dx, as nested lists
    [tear][state] of floats or arrays (batch,): the residuals stay 0 as the states move."""
    entries = [np.asarray(v, dtype=float) for row in by_tears + by_states for v in row]
    batch = np.broadcast_shapes(*(v.shape for v in entries))
    nt, n = len(by_tears), len(by_states[0]) if by_states else 0
    a = np.empty(batch + (nt, nt))
    b = np.empty(batch + (nt, n))
    for i, row in enumerate(by_tears):
        for k, v in enumerate(row):
            a[..., i, k] = v
    for i, row in enumerate(by_states):
        for j, v in enumerate(row):
            b[..., i, j] = v
    moves = -np.linalg.solve(a, b)
    return [[moves[..., k, j] for j in range(n)] for k in range(nt)]


def host(module: str, func: str, directory: str):
    try:
        return load_function(module, func, directory)
    except HostError as exc:
        raise ModelError(str(exc)) from None


def call_host(fn, n_outputs: int, place, t, *args):
    """Call a host function with whole arrays; check that it returns what the spec says."""
    try:
        result = fn(*args)
    except ModelError:
        raise
    except (Exception, SystemExit) as exc:  # SystemExit: `{sys.exit}` ends the run, not polesynth
        raise ModelError(f"host function `{_name(fn)}` raised {type(exc).__name__}: {exc}",
                         place, t) from None
    return _outputs(fn, result, n_outputs, place, t)


def member_by_member(fn, n_outputs: int, place, t, *args):
    """Call a host function marked `scalar` once per member of the batch, with floats."""
    arrays = [a for a in args if isinstance(a, np.ndarray) and a.ndim > 0]
    if not arrays:
        return call_host(fn, n_outputs, place, t, *args)
    size = np.broadcast(*arrays).shape[0]
    per_member = []
    for k in range(size):
        member = [a[k] if isinstance(a, np.ndarray) and a.ndim > 0 else a for a in args]
        member = [float(m) if isinstance(m, np.generic) else m for m in member]
        out = call_host(fn, n_outputs, place, t, *member)
        per_member.append(out if n_outputs > 1 else (out,))
    columns = [np.array([m[i] for m in per_member], dtype=float) for i in range(n_outputs)]
    return tuple(columns) if n_outputs > 1 else columns[0]


def _outputs(fn, result, n_outputs, place, t):
    if n_outputs == 1:
        if isinstance(result, tuple):
            if len(result) != 1:
                raise ModelError(f"host function `{_name(fn)}` returned {len(result)} values; "
                                 "the relation has 1 output", place, t)
            return result[0]
        return result
    if not isinstance(result, (tuple, list)) or len(result) != n_outputs:
        got = len(result) if isinstance(result, (tuple, list)) else 1
        raise ModelError(f"host function `{_name(fn)}` returned {got} value(s); the relation has "
                         f"{n_outputs} outputs", place, t)
    return tuple(result)


def _name(fn) -> str:
    return f"{getattr(fn, '__module__', '?')}.{getattr(fn, '__name__', '?')}".replace(
        "polesynth_host_", "")


def fsign(x):
    """sign() on a float, for the `math` variant of the generated code."""
    return 1.0 if x > 0 else -1.0 if x < 0 else 0.0


def missing(name: str, place):
    raise ModelError(f"parameter `{name}` has no value; give it one with `--set {name}=...` "
                     "or where its component is instantiated", place)


# The branches of the `if`s, frozen between events: relation text -> its value. Empty (and
# `capturing` False): every relation is evaluated. While capturing, each evaluation is kept;
# while frozen, the kept value is used. The event loop of one member sets them.
FROZEN: dict[str, object] = {}
_state = {"capturing": False}


def mode(key: str, value):
    """The value of an `if` relation: as computed, or as frozen at the last event."""
    if _state["capturing"]:
        FROZEN[key] = value
        return value
    return FROZEN.get(key, value)


def capture_modes(evaluate):
    """Evaluate the model once with every relation computed and kept: the branches until the
    next event."""
    FROZEN.clear()
    _state["capturing"] = True
    try:
        evaluate()
    finally:
        _state["capturing"] = False


def release_modes():
    FROZEN.clear()


def check(condition, message, place, t):
    """An assertion of the spec: stop the run with its message where it fails."""
    if not np.all(condition):
        failing = np.flatnonzero(~np.asarray(condition, dtype=bool))
        raise ModelError(f"assertion failed: {message}" if message else "assertion failed",
                         place, t, int(failing[0]) if np.ndim(condition) else None)


# ---- the arrays kept whole ----------------------------------------------------------------


def box(offset: int, counts: tuple[int, ...], strides: tuple[int, ...]) -> np.ndarray:
    """The 0-based elements offset + sum(strides[l]*n_l), n_l over range(counts[l]), in the
    order of a nest of loops (the last fastest)."""
    out = np.full(counts, offset, dtype=np.int64)
    for axis, (stride, n) in enumerate(zip(strides, counts)):
        shape = [1] * len(counts)
        shape[axis] = n
        out = out + stride * np.arange(n, dtype=np.int64).reshape(shape)
    return out.ravel()


def _view(a: np.ndarray, where) -> np.ndarray:
    offset, counts, strides = where
    step = a.strides[0]
    return np.lib.stride_tricks.as_strided(
        a[offset:], shape=tuple(counts) + a.shape[1:],
        strides=tuple(s * step for s in strides) + a.strides[1:])


def take(a: np.ndarray, where) -> np.ndarray:
    """The elements of a box, where = (offset, counts, strides), as a view of shape
    counts (+ the batch's): no copy."""
    return _view(a, where)


def put(a: np.ndarray, where, value) -> None:
    """Writes `value` (of the box's shape, or one for all) into the elements of a box."""
    _view(a, where)[...] = value


def part(x, start: int, n: int) -> np.ndarray:
    """x[start:start + n] as an array (x an array of the states, or their list)."""
    return np.asarray(x[start:start + n], dtype=float)


def buffer(n: int, like) -> np.ndarray:
    """n elements of the batch's shape, 0 until the code computes them."""
    return np.zeros((n,) + np.shape(like[0] if len(like) else 0.0))


def joined(scalars: list, arrays: list) -> np.ndarray:
    """The scalar values, then the arrays' elements, as one array (n, batch...)."""
    shape = np.broadcast_shapes(*[np.shape(v) for v in scalars],
                                *[np.shape(a)[1:] for a in arrays])
    parts = [np.broadcast_to(np.asarray(v, dtype=float), shape)[None] for v in scalars]
    parts += [np.broadcast_to(a, (len(a),) + shape) for a in arrays]
    return np.concatenate(parts) if parts else np.zeros((0,) + shape)


def filled(n: int, value, elements: dict[int, object] | None = None) -> np.ndarray:
    """n elements of `value`, those of `elements` (0-based -> value) as given."""
    shape = np.shape(value)
    for v in (elements or {}).values():
        shape = np.broadcast_shapes(shape, np.shape(v))
    out = np.empty((n,) + shape)
    out[...] = value
    for k, v in (elements or {}).items():
        out[k] = v
    return out


def elements(name: str, n: int) -> list[str]:
    """The names of an array's elements: `x[1]` to `x[n]`."""
    return [f"{name}[{k}]" for k in range(1, n + 1)]


def gathered(p: dict, name: str, n: int):
    """A parameter array's values as one array (of a batch: an element a row), from the
    parameters' values p."""
    return np.array(np.broadcast_arrays(*[np.asarray(p[element], dtype=float)
                                          for element in elements(name, n)]))


class ByArray(dict):
    """name -> what the spec says of it (a unit, a documentation), where the elements of an
    array kept whole (`T[5]`, `der(T[5])`) have their array's (`T`, `der(T)`): the module
    names the array once, not a million times."""

    def get(self, name, default=None):
        return self[name] if name in self or _array_name(name) in self else default

    def __missing__(self, name):
        array = _array_name(name)
        if array is None or not dict.__contains__(self, array):
            raise KeyError(name)
        return dict.__getitem__(self, array)


def element_of(name: str) -> tuple[str, int, bool] | None:
    """(the array, the 1-based index, whether a derivative) of an element's name: (`T`, 5,
    False) of `T[5]`, (`T`, 5, True) of `der(T[5])`; None where name is no element."""
    der = name.startswith("der(") and name.endswith(")")
    inner = name[4:-1] if der else name
    head, bracket, index = inner.rpartition("[")
    if not bracket or not index.endswith("]") or not index[:-1].isdigit():
        return None
    return head, int(index[:-1]), der


def _array_name(name: str) -> str | None:
    """`T` of `T[5]`, `der(T)` of `der(T[5])`; None where name is no element."""
    at = element_of(name)
    if at is None:
        return None
    return f"der({at[0]})" if at[2] else at[0]
